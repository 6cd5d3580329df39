function [summary, cols, wall_s] = paper_loop(varargin)
% PAPER_LOOP  The paper's closed loop stepped from Octave or MATLAB through hydroarc_mex.
%   summary = paper_loop()                      % the built-in paper scenario
%   summary = paper_loop('configs/paper.toml')  % the same values, from the file
%   summary = paper_loop('', {'controller.type', 'pid'})  % SOURCE and OVERRIDES as hydroarc_mex's
%   [summary, cols, wall_s] = paper_loop(...)   % also the recorded columns and the loop's time
%
% The same sequence as the C++ closed loop (src/sim/closed_loop.cpp), so the
% summary has the bits of `hydroarc run`'s summary.json: per sample k, the
% plant's true state and the sensors' reading at t_k, the controller reset
% from the first reading, the reference at t_k, the controller's step, then
% the plant over one period with the command held (the plant applies the
% scenario's computation delay). The summary is hydroarc's own metrics
% ('metrics': the window and saturation limit of the plant's scenario).
% The 'vector' forms of measure/reference/state avoid building a struct per
% call (about 5x cheaper in Octave); the struct forms carry the same values.
if nargin < 1
  varargin = {''};  % '' = the built-in paper scenario (configs/paper.toml writes it out)
end
c = hydroarc_mex('controller_create', varargin{:});
p = hydroarc_mex('plant_create', varargin{:});
% Freed however the function ends (an error, Ctrl-C): handles are not objects.
cleanup = onCleanup(@() free_handles(c, p));

info = hydroarc_mex('info', p);
n = info.samples;
T = info.control_period_s;
t = zeros(n, 1); theta_ref = t; theta = t; omega = t; p_load = t; u = t; status = t;
tic;
for k = 1:n
  t(k) = (k - 1) * T;                       % the plant's time, as PlantSimulator::time()
  x = hydroarc_mex('state', p, 'vector');   % true [theta omega p_load], for the record only
  m = hydroarc_mex('measure', p, 'vector'); % [t_s theta_rad p_load_Pa p_supply_Pa p_A_Pa p_B_Pa]
  if k == 1
    hydroarc_mex('reset', c, m);
  end
  r = hydroarc_mex('reference', p, 'vector');  % [theta_rad dtheta_rad_s ddtheta_rad_s2 d3theta_rad_s3]
  [u(k), status(k)] = hydroarc_mex('step', c, m, r);
  hydroarc_mex('advance', p, u(k));
  theta_ref(k) = r(1); theta(k) = x(1); omega(k) = x(2); p_load(k) = x(3);
end
wall_s = toc;
cols = struct('t', t, 'theta_ref', theta_ref, 'theta', theta, 'omega', omega, ...
              'p_load', p_load, 'u', u, 'status', status);
summary = hydroarc_mex('metrics', cols, p);
end

function free_handles(varargin)
for i = 1:numel(varargin)
  try
    hydroarc_mex('destroy', varargin{i});
  catch
    % already destroyed or stale after `clear mex`: nothing left to free
  end
end
end
