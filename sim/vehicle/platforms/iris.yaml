# 3DR Iris quadrotor as parameterised in Choi (2026) sec. 2.2 (a reproduction target).
# Each numeric value is {value, source}. "engineering estimate" marks values that no public
# source gives directly; the reasoning is in the source string.
name: iris
description: "3DR Iris quadrotor, Choi (2026) parameters (1.4 kg, 4 x 10-inch rotors, 3S LiPo)"
notes: |
  Paper vs public models: PX4's Gazebo Iris (PX4-SITL_gazebo-classic models/iris) weighs
  1.535 kg (base_link 1.5 kg + IMU, rotors); Choi (2026) uses 1.4 kg. We keep the paper's 1.4 kg
  for reproduction and take the PX4 model's inertia, rotor height and motor lag unchanged.
  Disc area: the paper's 0.203 m^2 total is 4 rotors of radius 0.1271 m, i.e. 10-inch props,
  which matches the 3DR Iris (10 x 4.7 props) and PX4's rotor radius 0.128 m: plausible.
  Feasibility (max_hover_thrust_share 0.7 of 4 x 7.07 N): hover share is 0.49 empty, 0.52 /
  0.59 / 0.66 at the paper's 0.1 / 0.3 / 0.5 kg payloads; the largest feasible payload is
  0.62 kg (3DR quoted ~0.4 kg). Heavier payloads (e.g. 1 kg or more) are not honestly feasible.
  Hover electrical power (model, 25 C, 50 % RH): about 145 W empty, 224 W with 0.5 kg.
mass_kg: {value: 1.4, source: "Choi 2026 sec 2.2 (PX4 Gazebo iris is 1.535 kg; paper value kept)"}
n_rotors: {value: 4, source: "3DR Iris quadrotor; Choi 2026"}
arm_length_m: {value: 0.25, source: "PX4 Gazebo iris rotor joints at (+-0.13, +-0.22) and (-0.13, +-0.20) m, i.e. 0.24-0.255 m from the CoM, approximated by a symmetric X of 0.25 m"}
rotor_radius_m: {value: 0.1271, source: "derived from Choi 2026 total disc area 0.203 m^2 / 4 rotors = pi R^2 (10-inch prop; PX4 iris uses 0.128 m)"}
rotor_height_m: {value: 0.023, source: "PX4 Gazebo iris rotor joint z = 0.023 m"}
rotor_azimuth_offset_deg: {value: 45.0, source: "X configuration (rotor 0 front-left at 45 deg)"}
inertia_kgm2: {value: [0.029125, 0.029125, 0.055225], source: "PX4 Gazebo iris base_link inertia (for 1.5 kg; not rescaled to 1.4 kg)"}
max_thrust_per_rotor_n: {value: 7.07, source: "PX4 Gazebo iris motorConstant 5.84e-6 N/(rad/s)^2 x maxRotVelocity 1100^2 rad^2/s^2"}
motor_time_constant_s: {value: 0.019, source: "PX4 Gazebo iris timeConstantUp 0.0125 s / timeConstantDown 0.025 s, mean"}
drag_coefficient: {value: 0.3, source: "Choi 2026 sec 2.2 Eq. (3)"}
frontal_area_m2: {value: 0.09, source: "Choi 2026 sec 2.2 Eq. (3)"}
max_tilt_deg: {value: 35.0, source: "PX4 MPC_TILTMAX_AIR default 45 deg; 35 deg chosen to keep thrust margin (engineering estimate)"}
max_hover_thrust_share: {value: 0.7, source: "engineering estimate: keep >= 30 % thrust for control authority"}
avionics_power_w: {value: 5.0, source: "engineering estimate: Pixhawk + GPS + telemetry radio ~ 3-6 W"}
rotor:
  thrust_coefficient: {value: 0.014, source: "engineering estimate: C_T = T/(rho A (Omega R)^2) = 0.129 x C_T,APC; APC 10x4.7 static C_T,APC ~ 0.11 (UIUC propeller database)"}
  solidity: {value: 0.12, source: "engineering estimate: 2 blades, mean chord ~ 24 mm, sigma = 2c/(pi R)"}
  blade_cd0: {value: 0.025, source: "engineering estimate: low-Reynolds (~1e5) blade section mean profile drag, chosen with C_T and kappa to give hover figure of merit ~ 0.68 (UIUC database static FM of 10-inch props 0.6-0.7)"}
  induced_power_factor: {value: 1.15, source: "Leishman, Principles of Helicopter Aerodynamics 2nd ed. (2006) sec 2.8: kappa ~ 1.15 for hover"}
  profile_k: {value: 4.65, source: "Leishman 2006 sec 5.4 / Bramwell: P0 = sigma Cd0/8 rho A (Omega R)^3 (1 + K mu^2), K = 4.65 (K = 3 for the simple radial-flow-neglected result)"}
  rotor_drag_coefficient: {value: 0.0, source: "not in Choi (2026)'s parameterisation (isolated rotors, body drag only); the realistic parameter set carries the M100-learned value (rule transfer_platforms)"}
  wake_interference: {value: 0.0, source: "not in Choi (2026)'s parameterisation; the realistic parameter set carries the M100-learned value"}
  induced_mu_slope: {value: 0.0, source: "0 = primary physics (constant kappa); nonzero only in the model-form alternative"}
motor:
  kv_rpm_per_v: {value: 850.0, source: "3DR Iris AC2830-358 motors, 850 Kv (3DR Iris+ spec)"}
  resistance_ohm: {value: 0.12, source: "engineering estimate: typical phase-to-phase resistance of 28xx 850 Kv outrunners"}
  no_load_current_a: {value: 0.5, source: "engineering estimate: typical no-load current of 28xx outrunners at 10 V"}
  esc_efficiency: {value: 0.95, source: "engineering estimate: modern BLHeli-class ESC at part load (Choi 2026 uses 0.90 in its own Eq. (6))"}
battery:
  cells_series: {value: 3, source: "3DR Iris+ 3S 5.1 Ah LiPo"}
  capacity_ah: {value: 5.1, source: "3DR Iris+ 3S 5.1 Ah LiPo"}
  mass_kg: {value: 0.36, source: "engineering estimate: 3S 5.1 Ah LiPo ~ 0.36 kg (included in mass_kg)"}
  rated_energy_wh: {value: 56.61, source: "3DR Iris+ 3S 5.1 Ah, 11.1 V nominal: 5.1 Ah x 11.1 V"}
  r0_ohm: {value: 0.021, source: "engineering estimate: ~ 7 mOhm per 5 Ah cell incl. wiring, 3 in series"}
  r1_ohm: {value: 0.012, source: "engineering estimate: polarisation resistance ~ 0.6 R0"}
  c1_farad: {value: 2500.0, source: "engineering estimate: RC time constant R1 C1 = 30 s"}
  cutoff_v_per_cell: {value: 3.2, source: "engineering estimate: loaded LiPo cut-off 3.3 V/cell (PX4 BAT_V_EMPTY-class value), lowered by 0.1 V because the rated-energy OCV table lies ~0.1 V below the Chen shape at low charge"}
  ocv_soc:
    value: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0]
    source: "grid for the OCV table (every 5 % state of charge)"
  ocv_v_per_cell:
    value: [1.831, 3.241, 3.4997, 3.5582, 3.5822, 3.6007, 3.6192, 3.6389, 3.6604, 3.684, 3.7103, 3.7394, 3.7719, 3.8082, 3.8486, 3.8936, 3.9434, 3.9986, 4.0595, 4.1265, 4.2]
    source: "Chen & Rincon-Mora (2006), IEEE Trans. Energy Convers. 21(2):504-511, Eq. (6) polymer Li-ion OCV fit V(s) = -1.031 exp(-35 s) + 3.685 + 0.2156 s - 0.1178 s^2 + 0.3201 s^3 (4.103 V full, 3.797 V mean), tabulated every 5 %, rescaled about full charge, v = 4.2 - 1.635 (4.103 - V(s)), so that full charge is 4.2 V and the mean over 0-100 % SoC is 3.7 V: the table then stores the rated 56.61 Wh (capacity x nominal voltage); the rescaling is an engineering adjustment (the shape below ~10 % SoC is crude, but cut-off comes first)"
  reference_temperature_c: {value: 25.0, source: "temperature at which capacity and resistances are specified (engineering convention)"}
  capacity_temp_coeff_per_k: {value: 0.005, source: "engineering estimate: LiPo usable capacity ~ -0.5 %/K below 25 C (about 88 % at 0 C), a linear fit in the range reported for Li-polymer cells (e.g. Waag, Kabitz & Sauer 2013, Appl. Energy 102:885)"}
  capacity_factor_min: {value: 0.5, source: "engineering estimate: floor of the linear capacity fit (very cold)"}
  capacity_factor_max: {value: 1.05, source: "engineering estimate: ceiling of the linear capacity fit (warm cells give at most a few % more)"}
  resistance_activation_k: {value: 2400.0, source: "engineering estimate: Arrhenius Ea/R_gas with Ea ~ 20 kJ/mol, within the 20-50 kJ/mol range reported for Li-ion internal resistance (e.g. Waag et al. 2013); R(0 C)/R(25 C) = 2.1"}
paper:
  mass_kg: {value: 1.4, source: "Choi 2026 sec 2.2"}
  drag_coefficient: {value: 0.3, source: "Choi 2026 sec 2.2 Eq. (3)"}
  frontal_area_m2: {value: 0.09, source: "Choi 2026 sec 2.2 Eq. (3)"}
  disc_area_m2: {value: 0.203, source: "Choi 2026 sec 2.2 Eq. (4)"}
  eta_motor: {value: 0.85, source: "Choi 2026 sec 2.2 Eq. (6)"}
  eta_esc: {value: 0.90, source: "Choi 2026 sec 2.2 Eq. (6)"}
  eta_prop_8ms: {value: 0.80, source: "Choi 2026 sec 2.2 (propeller efficiency at 8 m/s)"}
  eta_prop_16ms: {value: 0.65, source: "Choi 2026 sec 2.2 (propeller efficiency at 16 m/s)"}
  battery_loss_factor: {value: 0.05, source: "Choi 2026 sec 2.2 Eq. (8)"}
  payloads_kg: {value: [0.1, 0.3, 0.5], source: "Choi 2026 sec 2.2 (Experiment 2 payloads)"}
