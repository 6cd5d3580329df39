% HYDROARC_MEX  hydroarc's controller, plant and runs from Octave or MATLAB (docs/matlab.md).
%   h = hydroarc_mex('controller_create', SOURCE [, OVERRIDES])
%   h = hydroarc_mex('plant_create', SOURCE [, OVERRIDES])
%       SOURCE: '' (the built-in paper scenario) or a TOML file's path;
%       OVERRIDES: {'key', value; ...} or struct('controller__adapt', false) ('__' for '.'),
%       checked as `hydroarc run --set` checks them.
%   hydroarc_mex('reset', c, m0)            [u_V, status, u_unsat_V] = hydroarc_mex('step', c, m, r)
%   m = hydroarc_mex('measure', p [, 'vector'])    % t_s theta_rad p_load_Pa p_supply_Pa p_A_Pa p_B_Pa
%   r = hydroarc_mex('reference', p [, 'vector'])  % theta_rad dtheta_rad_s ddtheta_rad_s2 d3theta_rad_s3
%   x = hydroarc_mex('state', p [, 'vector'])      % true theta_rad omega_rad_s p_load_Pa (logging)
%   u = hydroarc_mex('advance', p, u_V)     hydroarc_mex('time' | 'info' | 'period', p)
%   s = hydroarc_mex('metrics', cols, p)    % cols: t theta_ref theta omega p_load u status
%   r = hydroarc_mex('run', SOURCE [, OVERRIDES])  % r.columns, r.summary
%   k = hydroarc_mex('keys')   hydroarc_mex('estimates', c)   hydroarc_mex('destroy', h)
%   hydroarc_mex('version')    hydroarc_mex('live')
% Errors: identifiers hydroarc:config, hydroarc:args, hydroarc:handle, hydroarc:value.
% Handles die with `clear hydroarc_mex` (Octave: also `clear functions`; MATLAB: `clear mex`).
% This file holds the help text only: the MEX file beside it takes precedence.
function varargout = hydroarc_mex(varargin) %#ok<STOUT,INUSD>
error('hydroarc:nomex', 'hydroarc_mex.mex is not built or not on the path (docs/matlab.md)');
end
