function [cols, wall_s] = pure_octave_pid_loop(duration_s)
% PURE_OCTAVE_PID_LOOP  The paper scenario with controller.type = "pid", written
% in plain Octave (no MEX in the loop): the baseline of bench/run_octave_loop.sh.
%   [cols, wall_s] = pure_octave_pid_loop(duration_s)
% Plant: eqs. 3-7 as src/model/swing_cylinder.hpp (no arm effects, no spool
% lag, the paper's values), RK4 at plant_step_s with the command held;
% disturbance tau_d = offset + amplitude sin(w t); sensors pass-through;
% controller: src/core/control/pid.cpp (filtered derivative, conditional
% integration, nominal velocity feed-forward through the orifice law), its
% output limited to +-u_max. The parameters are the built-in scenario's
% defaults, read once from hydroarc_mex('keys') (the paper's values), not
% copied here. Not bit for bit with the C++ (the guard's measured dt is taken
% as T); the bench checks it agrees with the MEX loop to 1e-6 relative.
k = hydroarc_mex('keys');
v = containers.Map({k.key}, {k.default});
num = @(key) str2double(v(key));
T = num('simulation.control_period_s');
h = num('simulation.plant_step_s');
sub = round(T / h);
n = round(duration_s / T);
Ps = num('plant.supply_pressure_Pa'); I = num('plant.inertia_kgm2'); b = num('plant.viscous_Nms_per_rad');
KTA = num('plant.torque_arm_m') * num('plant.ram_area_m2');
stiff = 4.0 * num('plant.bulk_modulus_Pa') / num('plant.total_volume_m3');
negkin = -num('plant.ram_area_m2') * num('plant.displacement_per_rad_m');
Cm = num('plant.leakage_m3_per_sPa'); Kv = num('plant.valve_gain'); umax_p = num('plant.u_max_V');
d0 = num('disturbance.offset_Nm'); d1 = num('disturbance.amplitude_Nm'); dw = num('disturbance.frequency_rad_s');
ra = num('reference.amplitude_rad'); rw = num('reference.frequency_rad_s'); r0 = num('reference.offset_rad');
kp = num('pid.kp'); ki = num('pid.ki'); kd = num('pid.kd'); tf = num('pid.derivative_filter_s');
umax = num('controller.u_max_V'); Psn = num('controller.supply_pressure_Pa');
Kvn = num('controller.valve_gain'); floor_ = num('controller.pressure_floor_Pa');
Dn = num('controller.displacement_m3_per_rad');

t = zeros(n, 1); theta_ref = t; theta = t; omega = t; p_load = t; u = t; status = t;
x1 = 0; x2 = 0; x3 = 0;                        % theta, omega, p_L: the scenario's initial state
integ = 0; deriv = 0; e_prev = 0; u_prev = 0; primed = false;
tic;
for k = 1:n
  tk = (k - 1) * T;
  % Reference and the PID step (pid.cpp's doStep, then limitCommand).
  s = sin(rw * tk); c = cos(rw * tk);
  th_d = r0 + ra * s; dth_d = ra * rw * c;
  e = th_d - x1;
  de = 0; if primed, de = e - e_prev; end
  d_next = (tf * deriv + kd * de) / (tf + T);
  hold_ = ~(abs(u_prev) < umax) && ((e > 0 && u_prev > 0) || (e < 0 && u_prev < 0));
  if ~hold_
    integ = min(max(integ + ki * T * e, -umax), umax);
  end
  deriv = d_next;
  q = Dn * dth_d;
  drop = max(Psn - sign(q) * x3, floor_);
  u_raw = q / (Kvn * sqrt(drop)) + kp * e + integ + deriv;
  e_prev = e; primed = true; u_prev = u_raw;
  uk = min(max(u_raw, -umax), umax);
  st = double(abs(u_raw) > umax);              % kStatusSaturated
  t(k) = tk; theta_ref(k) = th_d; theta(k) = x1; omega(k) = x2; p_load(k) = x3;
  u(k) = uk; status(k) = st;
  % The plant over [tk, tk + T): RK4, the command held (saturated by the valve).
  up = min(max(uk, -umax_p), umax_p);
  % Eqs. 3-7 written out at each stage (an Octave function call per stage
  % costs more than the stage's arithmetic): tau_d, then the orifice's drop,
  % whose sign is the held command's all period long.
  if up > 0
    sg = -1;
  elseif up < 0
    sg = 1;
  else
    sg = 0;
  end
  kq = Kv * up;
  for i = 0:sub - 1
    ti = tk + i * h;
    tau = d0 + d1 * sin(dw * ti);
    a1 = x2;
    b1 = (KTA * x3 - b * x2 + tau) / I;
    c1 = stiff * (negkin * x2 - Cm * x3 + kq * sqrt(max(Ps + sg * x3, 0.0)));
    y1 = x1 + 0.5 * h * a1; y2 = x2 + 0.5 * h * b1; y3 = x3 + 0.5 * h * c1;
    tau = d0 + d1 * sin(dw * (ti + 0.5 * h));
    a2 = y2;
    b2 = (KTA * y3 - b * y2 + tau) / I;
    c2 = stiff * (negkin * y2 - Cm * y3 + kq * sqrt(max(Ps + sg * y3, 0.0)));
    y1 = x1 + 0.5 * h * a2; y2 = x2 + 0.5 * h * b2; y3 = x3 + 0.5 * h * c2;
    a3 = y2;
    b3 = (KTA * y3 - b * y2 + tau) / I;
    c3 = stiff * (negkin * y2 - Cm * y3 + kq * sqrt(max(Ps + sg * y3, 0.0)));
    y1 = x1 + h * a3; y2 = x2 + h * b3; y3 = x3 + h * c3;
    tau = d0 + d1 * sin(dw * (ti + h));
    a4 = y2;
    b4 = (KTA * y3 - b * y2 + tau) / I;
    c4 = stiff * (negkin * y2 - Cm * y3 + kq * sqrt(max(Ps + sg * y3, 0.0)));
    w6 = h / 6.0;
    x1 = x1 + w6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    x2 = x2 + w6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
    x3 = x3 + w6 * (c1 + 2.0 * c2 + 2.0 * c3 + c4);
  end
end
wall_s = toc;
cols = struct('t', t, 'theta_ref', theta_ref, 'theta', theta, 'omega', omega, ...
              'p_load', p_load, 'u', u, 'status', status);

end
