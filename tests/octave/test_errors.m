% Every error path of hydroarc_mex gives an Octave error with an identifier and
% a message saying what is wrong, never a crash; and the struct and vector
% forms agree. Run by CTest (octave.errors) with HYDROARC_MEX_DIR (the MEX),
% HYDROARC_BIN (the CLI, whose own message a bad value must carry) and
% HYDROARC_SOURCE_DIR set; exits 1 on the first failure.
1;  % a script file, not a function file

function expect_error(id, pattern, f, varargin)
  try
    f(varargin{:});
  catch err
    if ~strcmp(err.identifier, id) || isempty(regexp(err.message, pattern, 'once'))
      error('test:fail', 'expected %s matching /%s/, got %s: %s', id, pattern, ...
            err.identifier, err.message);
    end
    printf('ok   %-16s %s\n', id, err.message);
    return;
  end
  error('test:fail', 'expected error %s /%s/, got none', id, pattern);
end

function check(cond, what)
  if ~cond
    error('test:fail', 'FAIL %s', what);
  end
  printf('ok   %s\n', what);
end

function m = cli_message(bin, set)
  % The CLI's own message for a bad --set (exit 2, nothing written).
  [st, out] = system(sprintf('"%s" run --set "%s" --out "%s" 2>&1', bin, set, tempname()));
  check(st == 2, sprintf('hydroarc run --set %s exits 2', set));
  m = strtrim(regexprep(out, '^hydroarc: error: ', ''));
end

function v = struct2array_(s)
  v = cellfun(@(f) s.(f), fieldnames(s))';
end

function deal_two(mx, cmd)
  [a, b] = mx(cmd);  %#ok<ASGLU>
end

try
  addpath(getenv('HYDROARC_MEX_DIR'));
  bin = getenv('HYDROARC_BIN');
  src = getenv('HYDROARC_SOURCE_DIR');
  % Looked up by name at each call, so it still works after `clear mex`.
  mx = @(varargin) hydroarc_mex(varargin{:});

  % Keys: the library's message, the CLI's, naming key, value and what is allowed.
  want = cli_message(bin, 'plant.inertia_kgm2=-1');
  try
    mx('controller_create', '', {'plant.inertia_kgm2', -1});
    error('test:fail', 'bad value accepted');
  catch err
    check(strcmp(err.identifier, 'hydroarc:config'), 'bad value: hydroarc:config');
    check(~isempty(strfind(err.message, want)), ['bad value carries the CLI''s message: ' want]);
  end
  want = cli_message(bin, 'controller.nope=1');
  expect_error('hydroarc:config', regexptranslate('escape', want), mx, 'plant_create', {'controller.nope', 1});
  expect_error('hydroarc:config', 'controller.type.*"bogus".*nnarc', mx, 'controller_create', {'controller.type', 'bogus'});
  expect_error('hydroarc:config', 'nnarc.lambda.* -3', mx, 'controller_create', {'nnarc.lambda', int32(-3)});
  expect_error('hydroarc:config', 'controller.adapt.*"maybe"', mx, 'controller_create', struct('controller__adapt', 'maybe'));
  expect_error('hydroarc:config', 'plant.inertia_kgm2.*nan', mx, 'plant_create', struct('plant', struct('inertia_kgm2', NaN)));
  expect_error('hydroarc:config', 'pid.ki.* -1', mx, 'run', {'pid.kp', 2.5, 'pid.ki', -1});
  expect_error('hydroarc:config', 'integer', mx, 'controller_create', {'sensors.chamber_a.noise_seed', 2.5});
  expect_error('hydroarc:config', 'no/such/file.toml', mx, 'controller_create', 'no/such/file.toml');
  expect_error('hydroarc:config', 'upper bound', mx, 'controller_create', {'controller.type', 'nnarc_state'});
  expect_error('hydroarc:args', 'plant_create: OVERRIDES: key ''plant.inertia_kgm2'': expected .*1x2 double', mx, 'plant_create', {'plant.inertia_kgm2', [1 2]});
  expect_error('hydroarc:args', 'Nx2 cell', mx, 'plant_create', {'a', 1, 'b'});
  expect_error('hydroarc:args', 'key must be a char', mx, 'plant_create', {1, 2});
  expect_error('hydroarc:args', 'SOURCE', mx, 'plant_create', 42, {'a', 1});
  expect_error('hydroarc:args', 'struct or a cell', mx, 'plant_create', '', 42);
  % A relation between keys, as the CLI refuses it.
  expect_error('hydroarc:config', 'plant_step_s', mx, 'plant_create', {'simulation.plant_step_s', 3e-5});

  % Commands, argument counts, types and outputs.
  expect_error('hydroarc:args', 'names the command', mx);
  expect_error('hydroarc:args', 'command .*1x1 double', mx, 42);
  expect_error('hydroarc:args', '''nope'': no such command; allowed: controller_create', mx, 'nope');
  c = mx('controller_create', '');
  p = mx('plant_create', 'configs/paper.toml');
  expect_error('hydroarc:args', 'step: expected .*C, M, R.*got 1 argument', mx, 'step', c);
  expect_error('hydroarc:args', 'at most 1 output', @() deal_two(mx, 'version'));
  m = mx('measure', p);
  r = mx('reference', p);
  expect_error('hydroarc:args', 'M: expected a struct or a real double vector of 3 to 6', mx, 'step', c, 'abc', r);
  expect_error('hydroarc:args', 'M: no field ''theta_rad''', mx, 'step', c, struct('t_s', 0), r);
  expect_error('hydroarc:args', 'unknown field ''p_a_Pa''', mx, 'step', c, setfield(m, 'p_a_Pa', 1), r);
  expect_error('hydroarc:args', 'M.theta_rad: expected a real scalar, got a 1x2 double', mx, 'step', c, setfield(m, 'theta_rad', [1 2]), r);
  expect_error('hydroarc:args', 'R: .*of 4 elements, got a 1x3 double', mx, 'step', c, m, [1 2 3]);
  expect_error('hydroarc:args', 'FORM = ''table''', mx, 'measure', p, 'table');
  expect_error('hydroarc:value', 'U = nan: allowed a finite command', mx, 'advance', p, NaN);
  expect_error('hydroarc:args', 'U: expected a real scalar', mx, 'advance', p, 'x');
  expect_error('hydroarc:args', 'COLUMNS: no column ''status''', mx, 'metrics', struct('t', 0, 'theta_ref', 0, 'theta', 0, 'omega', 0, 'p_load', 0, 'u', 0), 5);
  cols = struct('t', [0; 1], 'theta_ref', [0; 0], 'theta', [0; 0], 'omega', [0; 0], 'p_load', [0; 0], 'u', [0; 0], 'status', [0; 0.5]);
  expect_error('hydroarc:args', 'status\(2\) = 0.5', mx, 'metrics', cols, 5);
  cols.u = 0;
  expect_error('hydroarc:args', 'u: 1 rows, but t has 2', mx, 'metrics', cols, 5);

  % Handles: foreign (the other kind), random numbers, forged, destroyed, stale.
  expect_error('hydroarc:handle', 'is a plant handle; expected a controller handle', mx, 'step', p, m, r);
  expect_error('hydroarc:handle', 'is a controller handle; expected a plant handle', mx, 'measure', c);
  expect_error('hydroarc:handle', 'expected a handle .*got a 1x1 double', mx, 'step', 3.7, m, r);
  expect_error('hydroarc:handle', 'expected a handle .*got a 1x2 double', mx, 'step', double(c), m, r);
  expect_error('hydroarc:handle', 'not a handle of this session', mx, 'step', uint64([12345 678]), m, r);
  expect_error('hydroarc:handle', 'never issued', mx, 'step', [c(1), c(2) + 1000], m, r);
  expect_error('hydroarc:handle', 'never issued', mx, 'step', [c(1), uint64(0)], m, r);
  c2 = mx('controller_create', '');
  mx('destroy', c2);
  expect_error('hydroarc:handle', 'destroyed controller handle', mx, 'step', c2, m, r);
  expect_error('hydroarc:handle', 'destroyed controller handle', mx, 'destroy', c2);
  check(mx('live') == 2, 'failed calls left no object behind (2 live)');

  % The struct and vector forms are the same values; p_A_Pa, p_B_Pa NaN without chamber sensors.
  check(isequal(fieldnames(m)', {'t_s', 'theta_rad', 'p_load_Pa', 'p_supply_Pa', 'p_A_Pa', 'p_B_Pa'}), 'measurement fields');
  check(isnan(m.p_A_Pa) && isnan(m.p_B_Pa) && isnan(m.p_supply_Pa), 'no chamber sensors: p_A_Pa, p_B_Pa NaN');
  mv = mx('measure', p, 'vector');
  check(isequaln(mv, struct2array_(m)), 'measure vector == struct');
  c3 = mx('controller_create', '');
  [u1, s1, uu1] = mx('step', c, m, r);
  [u2, s2, uu2] = mx('step', c3, mv, mx('reference', p, 'vector'));
  check(u1 == u2 && s1 == s2 && uu1 == uu2, 'step with structs == step with vectors');
  mx('destroy', c3);
  % Two-chamber plant with both transducers: the chamber pressures reach Octave.
  p2 = mx('plant_create', '', {'plant.model', 'two_chamber'; 'sensors.chamber_a.enabled', true; 'sensors.chamber_b.enabled', true});
  m2 = mx('measure', p2);
  check(isfinite(m2.p_A_Pa) && isfinite(m2.p_B_Pa) && m2.p_A_Pa > 0, 'two-chamber: p_A_Pa, p_B_Pa measured');
  mx('destroy', p2);
  check(~isempty(strfind(evalc('help hydroarc_mex'), 'controller_create')), 'help hydroarc_mex');
  k = mx('keys');
  check(numel(k) > 100 && any(strcmp({k.key}, 'controller.type')), 'keys lists the schema');

  % Stale handles: clearing the MEX file frees every object.
  clear hydroarc_mex;
  check(mx('live') == 0, 'clear hydroarc_mex freed every object');
  expect_error('hydroarc:handle', 'stale handle', mx, 'step', c, m, r);
  expect_error('hydroarc:handle', 'stale handle', mx, 'destroy', p);
  % Octave's `clear functions` is MATLAB's `clear mex` (Octave 7's `clear mex`
  % clears only a variable or function named mex).
  c = mx('controller_create', '');
  clear functions;  % also clears this script's functions: checked inline below
  try
    mx('reset', c, m);
    error('test:fail', 'FAIL a handle from before `clear functions` was accepted');
  catch err
    if ~strcmp(err.identifier, 'hydroarc:handle') || isempty(strfind(err.message, 'stale handle'))
      error('test:fail', 'FAIL after clear functions: %s: %s', err.identifier, err.message);
    end
    printf('ok   hydroarc:handle  %s\n', err.message);
  end
  if mx('live') ~= 0
    error('test:fail', 'FAIL clear functions left %d objects', mx('live'));
  end
  printf('ok   clear functions freed every object\n');
  printf('test_errors: all passed\n');
catch err
  fprintf(2, 'test_errors: %s\n', err.message);
  exit(1);
end
