# Yuneec Typhoon H480 hexacopter as parameterised in Choi (2026) sec. 2.2 (a reproduction target).
# Each numeric value is {value, source}; "engineering estimate" marks values no public source gives.
name: typhoon_h480
description: "Yuneec Typhoon H480 hexacopter, Choi (2026) parameters (1.85 kg, 6 rotors, 4S LiPo)"
notes: |
  Paper vs public models: PX4's Gazebo typhoon_h480 (PX4-SITL_gazebo-classic) weighs 2.665 kg in
  total (base_link 2.02 kg plus gimbal, legs, rotors) and Yuneec quotes ~1.95 kg; Choi (2026) uses
  1.85 kg. We keep the paper's 1.85 kg and take the PX4 model's inertia, geometry and motor lag.
  Disc area: the paper's 0.424 m^2 total means 6 rotors of radius 0.150 m (11.8-inch props).
  That is NOT geometrically plausible for this airframe: PX4's model uses 0.128 m rotors on a
  0.243 m arm, and on a 0.243 m hexagon adjacent hubs are only 0.243 m apart, so 0.150 m discs
  would overlap by 57 mm. We keep the paper's disc area for reproduction (momentum theory here
  ignores disc overlap); with PX4's radius the total would be 0.309 m^2 and induced power ~17 %
  higher.
  Feasibility (0.7 of 6 x 10 N): hover share 0.30 empty, 0.39 / 0.47 / 0.63 at the paper's
  0.5 / 1 / 2 kg; largest feasible payload 2.43 kg.
mass_kg: {value: 1.85, source: "Choi 2026 sec 2.2 (PX4 Gazebo typhoon_h480 is 2.665 kg; paper value kept)"}
n_rotors: {value: 6, source: "Yuneec Typhoon H480 hexacopter; Choi 2026"}
arm_length_m: {value: 0.243, source: "PX4 Gazebo typhoon_h480 rotor links at 0.2427 m from the CoM (e.g. rotor_4 at (-0.0019, 0.2427, 0.0822))"}
rotor_radius_m: {value: 0.1500, source: "derived from Choi 2026 total disc area 0.424 m^2 / 6 = pi R^2 (PX4 model uses 0.128 m; see notes)"}
disc_overlap_allowance: {value: 0.20, source: "documented exception (see notes): Choi 2026's disc area 0.424 m^2 on PX4's 0.243 m arms gives discs overlapping by 57 mm, 19 % of a diameter, physically inconsistent but kept to reproduce the paper"}
rotor_height_m: {value: 0.082, source: "PX4 Gazebo typhoon_h480 rotor link z = 0.0822 m"}
rotor_azimuth_offset_deg: {value: 30.0, source: "PX4 Gazebo typhoon_h480 rotors at azimuths 30, 90, 150, 210, 270, 330 deg"}
inertia_kgm2: {value: [0.011, 0.015, 0.021], source: "PX4 Gazebo typhoon_h480 base_link inertia (for 2.02 kg; not rescaled)"}
max_thrust_per_rotor_n: {value: 10.0, source: "engineering estimate: ~1 kgf per rotor for a 480-mm 4S hexacopter (PX4's 8.55e-6 x 1500^2 = 19 N is unrealistically high)"}
motor_time_constant_s: {value: 0.019, source: "PX4 Gazebo typhoon_h480 timeConstantUp 0.0125 s / timeConstantDown 0.025 s, mean"}
drag_coefficient: {value: 0.25, source: "Choi 2026 sec 2.2 Eq. (3)"}
frontal_area_m2: {value: 0.08, source: "Choi 2026 sec 2.2 Eq. (3)"}
max_tilt_deg: {value: 35.0, source: "engineering estimate (PX4 MPC_TILTMAX_AIR default 45 deg)"}
max_hover_thrust_share: {value: 0.7, source: "engineering estimate: keep >= 30 % thrust for control authority"}
avionics_power_w: {value: 8.0, source: "engineering estimate: flight controller, GPS, video link (camera/gimbal not powered in this model)"}
rotor:
  thrust_coefficient: {value: 0.014, source: "engineering estimate: C_T = 0.129 x C_T,APC with static C_T,APC ~ 0.11 for 10-12 inch props (UIUC propeller database)"}
  solidity: {value: 0.12, source: "engineering estimate: 2 blades, sigma = 2c/(pi R)"}
  blade_cd0: {value: 0.025, source: "engineering estimate: low-Reynolds blade profile drag giving hover FM ~ 0.68"}
  induced_power_factor: {value: 1.15, source: "Leishman, Principles of Helicopter Aerodynamics 2nd ed. (2006) sec 2.8"}
  profile_k: {value: 4.65, source: "Leishman 2006 sec 5.4 / Bramwell: K = 4.65 in (1 + K mu^2)"}
  rotor_drag_coefficient: {value: 0.0, source: "not in Choi (2026)'s parameterisation (isolated rotors, body drag only); the realistic parameter set carries the M100-learned value (rule transfer_platforms)"}
  wake_interference: {value: 0.0, source: "not in Choi (2026)'s parameterisation; the realistic parameter set carries the M100-learned value"}
  induced_mu_slope: {value: 0.0, source: "0 = primary physics (constant kappa); nonzero only in the model-form alternative"}
motor:
  kv_rpm_per_v: {value: 600.0, source: "engineering estimate: Kv such that 4S no-load speed exceeds the max-thrust speed (~6300 rpm) by ~30 %"}
  resistance_ohm: {value: 0.15, source: "engineering estimate: typical winding resistance of 600-Kv 28xx/35xx outrunners"}
  no_load_current_a: {value: 0.4, source: "engineering estimate"}
  esc_efficiency: {value: 0.95, source: "engineering estimate (Choi 2026 uses 0.90 in its own Eq. (6))"}
battery:
  cells_series: {value: 4, source: "Yuneec Typhoon H 4S 5400 mAh 14.8 V LiPo (manufacturer spec)"}
  capacity_ah: {value: 5.4, source: "Yuneec Typhoon H 4S 5400 mAh LiPo (manufacturer spec)"}
  mass_kg: {value: 0.45, source: "engineering estimate: 4S 5.4 Ah LiPo ~ 0.45 kg (included in mass_kg)"}
  rated_energy_wh: {value: 79.92, source: "Yuneec Typhoon H 4S 5400 mAh, 14.8 V nominal: 5.4 Ah x 14.8 V"}
  r0_ohm: {value: 0.028, source: "engineering estimate: ~ 7 mOhm per cell incl. wiring, 4 in series"}
  r1_ohm: {value: 0.017, source: "engineering estimate: ~ 0.6 R0"}
  c1_farad: {value: 1800.0, source: "engineering estimate: RC time constant ~ 30 s"}
  cutoff_v_per_cell: {value: 3.2, source: "engineering estimate: loaded LiPo cut-off 3.3 V/cell, lowered by 0.1 V because the rated-energy OCV table lies ~0.1 V below the Chen shape at low charge"}
  ocv_soc:
    value: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0]
    source: "grid for the OCV table (every 5 % state of charge)"
  ocv_v_per_cell:
    value: [1.831, 3.241, 3.4997, 3.5582, 3.5822, 3.6007, 3.6192, 3.6389, 3.6604, 3.684, 3.7103, 3.7394, 3.7719, 3.8082, 3.8486, 3.8936, 3.9434, 3.9986, 4.0595, 4.1265, 4.2]
    source: "Chen & Rincon-Mora (2006), IEEE Trans. Energy Convers. 21(2):504-511, Eq. (6) polymer Li-ion OCV fit V(s) = -1.031 exp(-35 s) + 3.685 + 0.2156 s - 0.1178 s^2 + 0.3201 s^3 (4.103 V full, 3.797 V mean), tabulated every 5 %, rescaled about full charge, v = 4.2 - 1.635 (4.103 - V(s)), so that full charge is 4.2 V and the mean over 0-100 % SoC is 3.7 V: the table then stores the rated 79.92 Wh (capacity x nominal voltage); the rescaling is an engineering adjustment (the shape below ~10 % SoC is crude, but cut-off comes first)"
  reference_temperature_c: {value: 25.0, source: "temperature at which capacity and resistances are specified (engineering convention)"}
  capacity_temp_coeff_per_k: {value: 0.005, source: "engineering estimate: LiPo usable capacity ~ -0.5 %/K below 25 C (about 88 % at 0 C), a linear fit in the range reported for Li-polymer cells (e.g. Waag, Kabitz & Sauer 2013, Appl. Energy 102:885)"}
  capacity_factor_min: {value: 0.5, source: "engineering estimate: floor of the linear capacity fit (very cold)"}
  capacity_factor_max: {value: 1.05, source: "engineering estimate: ceiling of the linear capacity fit (warm cells give at most a few % more)"}
  resistance_activation_k: {value: 2400.0, source: "engineering estimate: Arrhenius Ea/R_gas with Ea ~ 20 kJ/mol, within the 20-50 kJ/mol range reported for Li-ion internal resistance (e.g. Waag et al. 2013); R(0 C)/R(25 C) = 2.1"}
paper:
  mass_kg: {value: 1.85, source: "Choi 2026 sec 2.2"}
  drag_coefficient: {value: 0.25, source: "Choi 2026 sec 2.2 Eq. (3)"}
  frontal_area_m2: {value: 0.08, source: "Choi 2026 sec 2.2 Eq. (3)"}
  disc_area_m2: {value: 0.424, source: "Choi 2026 sec 2.2 Eq. (4)"}
  eta_motor: {value: 0.85, source: "Choi 2026 sec 2.2 Eq. (6)"}
  eta_esc: {value: 0.90, source: "Choi 2026 sec 2.2 Eq. (6)"}
  eta_prop_8ms: {value: 0.80, source: "Choi 2026 sec 2.2"}
  eta_prop_16ms: {value: 0.55, source: "Choi 2026 sec 2.2"}
  battery_loss_factor: {value: 0.05, source: "Choi 2026 sec 2.2 Eq. (8)"}
  payloads_kg: {value: [0.5, 1.0, 2.0], source: "Choi 2026 sec 2.2 (Experiment 2 payloads)"}
