% examples/octave/paper_loop.m (the paper scenario stepped from Octave through
% hydroarc_mex) against `hydroarc run configs/paper.toml`: every field of the
% CLI's summary.json, bit for bit (exact equality; hex shown on a mismatch),
% and hydroarc_mex('run')'s summary too. Run by CTest (octave.paper_loop) with
% HYDROARC_MEX_DIR, HYDROARC_BIN and HYDROARC_SOURCE_DIR set; exits 1 on failure.
1;

function compare(name, got, want, where)
  % Exact: the same double, or both NaN (summary.json's null).
  same = isequal(got, want) || (isnumeric(got) && isnumeric(want) && isequaln(got, want));
  if ~same
    if isnumeric(got) && isnumeric(want) && numel(got) == numel(want)
      error('test:fail', '%s: %s = %s (%s), summary.json has %s (%s)', where, name, ...
            mat2str(got, 17), strjoin(cellstr(num2hex(got)), ' '), mat2str(want, 17), ...
            strjoin(cellstr(num2hex(want)), ' '));
    end
    error('test:fail', '%s: %s differs from summary.json', where, name);
  end
end

function ref = read_summary(path)
  % summary.json's fields; numbers read by sscanf (glibc's strtod: correctly
  % rounded, so the CLI's shortest round-trip digits give back its double).
  text = fileread(path);
  toks = regexp(text, '"(\w+)": ("[^"]*"|\[[^\]]*\]|[^,\n]+)', 'tokens');
  ref = struct();
  for i = 1:numel(toks)
    [k, v] = deal(toks{i}{1}, strtrim(toks{i}{2}));
    if v(1) == '"'
      ref.(k) = v(2:end-1);
    elseif strcmp(v, 'null')
      ref.(k) = NaN;
    elseif v(1) == '['
      ref.(k) = sscanf(strrep(v(2:end-1), ',', ' '), '%lf')';
    else
      ref.(k) = sscanf(v, '%lf');
    end
  end
end

function n = check_summary(s, ref, where)
  % Every summary.json field but the run's identity and wall time; the MEX
  % summary has nothing summary.json lacks (but its own wall time).
  skip = {'scenario', 'version', 'commit', 'wall_time_s'};
  n = 0;
  for f = fieldnames(ref)'
    if any(strcmp(f{1}, skip)), continue; end
    if ~isfield(s, f{1})
      error('test:fail', '%s: no field %s (summary.json has it)', where, f{1});
    end
    compare(f{1}, s.(f{1}), ref.(f{1}), where);
    n = n + 1;
  end
  extra = setdiff(fieldnames(s), [fieldnames(ref); {'wall_time_s'}]);
  if ~isempty(extra)
    error('test:fail', '%s: fields summary.json lacks: %s', where, strjoin(extra', ', '));
  end
end

try
  src = getenv('HYDROARC_SOURCE_DIR');
  addpath(getenv('HYDROARC_MEX_DIR'));
  addpath(fullfile(src, 'examples', 'octave'));
  config = fullfile(src, 'configs', 'paper.toml');
  out = tempname();
  [st, text] = system(sprintf('"%s" run "%s" --out "%s" --quiet', getenv('HYDROARC_BIN'), config, out));
  if st ~= 0
    error('test:fail', 'hydroarc run exited %d: %s', st, text);
  end
  ref = read_summary(fullfile(out, 'summary.json'));
  confirm_recursive_rmdir(false, 'local');
  rmdir(out, 's');

  [s, cols, wall] = paper_loop(config);
  n = check_summary(s, ref, 'paper_loop');
  printf('ok   paper_loop.m: %d fields of summary.json bit for bit (RMS %.17g rad = %s), loop %.2f s\n', ...
         n, s.rms_error_rad, num2hex(s.rms_error_rad), wall);
  if n < 10 || numel(cols.t) ~= ref.samples
    error('test:fail', 'compared %d fields over %d samples', n, numel(cols.t));
  end
  r = hydroarc_mex('run', config);
  check_summary(r.summary, ref, 'run');
  printf('ok   hydroarc_mex(''run''): the same summary; %d samples of %d columns\n', ...
         numel(r.columns.t), numel(fieldnames(r.columns)));
  % The loop's recorded columns are the run's, bit for bit.
  for f = fieldnames(cols)'
    compare(f{1}, cols.(f{1}), r.columns.(f{1}), 'columns');
  end
  printf('ok   the loop''s columns are run''s\n');
  if hydroarc_mex('live') ~= 0
    error('test:fail', 'paper_loop left %d objects', hydroarc_mex('live'));
  end
  printf('test_paper_loop: all passed\n');
catch err
  fprintf(2, 'test_paper_loop: %s\n', err.message);
  exit(1);
end
