# DJI Matrice 100, the validation vehicle of Rodrigues et al. (2021) and Choi (2026) Exp. 1.
# Each numeric value is {value, source}; "engineering estimate" marks values no public source gives.
name: m100
description: "DJI Matrice 100 quadrotor with TB48D 6S battery (validation vehicle, Rodrigues et al. 2021)"
notes: |
  Public values: frame 1755 g + TB48D 676 g battery (TB47D: 600 g), 6S LiHV 5700 mAh (TB47D
  4500 mAh), DJI 3510 motors (350 Kv), 13-inch 1345 props, 650 mm wheelbase, maximum take-off
  mass 3.6 kg (DJI M100 specifications; ../shared/data/rodrigues/README.md). We assume the
  TB48D (2.431 kg take-off mass); the dataset does not say which pack each flight used.
  Blade/motor values are engineering estimates chosen so that hover electrical power (~253 W at
  2.431 kg, 25 C) is consistent with DJI's published hover time with the TB48D (~28 min on
  ~130 Wh). NOTE: the Rodrigues hover flights (H, 0 g payload) draw ~460-480 W, far above this:
  the instrumented research vehicle was evidently heavier and/or less efficient than the stock
  spec; calibrating that gap against the data is the validation experiment's job, not this file's.
  Battery: TB47D/TB48D are 22.8 V nominal, 26.1 V full (4.35 V/cell LiHV); rest voltages up to
  25.7 V appear in the dataset, so the OCV table is scaled to 4.35 V/cell.
  Feasibility (0.7 of 4 x 16 N): hover share 0.37 empty, 0.41 / 0.45 at 0.25 / 0.5 kg; largest
  payload at the 0.7 share is 2.14 kg, but DJI's 3.6 kg maximum take-off mass limits it to 1.17 kg.
mass_kg: {value: 2.431, source: "DJI M100 spec: 1755 g frame + 676 g TB48D battery"}
n_rotors: {value: 4, source: "DJI M100 spec (quadrotor)"}
arm_length_m: {value: 0.325, source: "DJI M100 spec: diagonal wheelbase 650 mm"}
rotor_radius_m: {value: 0.1651, source: "DJI 1345 propeller: 13-inch diameter"}
rotor_height_m: {value: 0.05, source: "engineering estimate: motor mounts ~5 cm above the CoM"}
rotor_azimuth_offset_deg: {value: 45.0, source: "X configuration"}
inertia_kgm2: {value: [0.037, 0.037, 0.071], source: "engineering estimate: 4 x 0.12 kg motor/ESC/prop point masses at 0.325 m + 4 x 0.06 kg arm rods + 1.7 kg central box 0.2x0.2x0.1 m incl. battery"}
max_thrust_per_rotor_n: {value: 16.0, source: "engineering estimate: 3510/350 Kv at 6S with 1345 props, ~85 % of no-load speed (~6600 rpm) at C_T 0.012 gives ~16 N (1.6 kgf)"}
motor_time_constant_s: {value: 0.04, source: "engineering estimate: 13-inch rotors, slower than PX4's 10-inch models (0.0125-0.025 s)"}
drag_coefficient: {value: 0.6, source: "engineering estimate: bluff body with landing gear and battery compartment, Cd ~ 0.6 on frontal area"}
frontal_area_m2: {value: 0.07, source: "engineering estimate: ~0.3 m x 0.23 m projected body + gear (C_d A = 0.042 m^2)"}
max_tilt_deg: {value: 35.0, source: "DJI M100 spec: max tilt angle 35 deg"}
max_hover_thrust_share: {value: 0.7, source: "engineering estimate: keep >= 30 % thrust for control authority"}
avionics_power_w: {value: 25.0, source: "engineering estimate: N1 flight controller, Lightbridge datalink, GPS, plus the Rodrigues sensor suite (anemometer, logger)"}
rotor:
  thrust_coefficient: {value: 0.012, source: "engineering estimate: C_T = 0.129 x C_T,APC with static C_T,APC ~ 0.093 for a low-pitch 13 x 4.5 prop (UIUC propeller database range)"}
  solidity: {value: 0.09, source: "engineering estimate: 2 blades, mean chord ~ 23 mm, sigma = 2c/(pi R)"}
  blade_cd0: {value: 0.022, source: "engineering estimate: profile drag giving hover FM ~ 0.71"}
  induced_power_factor: {value: 1.15, source: "Leishman, Principles of Helicopter Aerodynamics 2nd ed. (2006) sec 2.8"}
  profile_k: {value: 4.65, source: "Leishman 2006 sec 5.4 / Bramwell: K = 4.65 in (1 + K mu^2)"}
  rotor_drag_coefficient: {value: 1.0, source: "literature synthesis (prior, refitted by Experiment 1): linear rotor drag k = 0.01-0.06 s/m at hover in the quadrotor literature (Faessler et al. 2018 code, RotorPy, Forster 2015 as implemented in gym-pybullet-drones, RotorS defaults), i.e. c = k Omega R = 0.7-2.1 for those rotors; sim/vehicle/platforms/SOURCES.md"}
  wake_interference: {value: 0.5, source: "engineering estimate (prior, refitted by Experiment 1): rear rotors meet about half the fully developed wake of the front rotors in fast edgewise flight (physical limit 2)"}
  induced_mu_slope: {value: 0.0, source: "0 = primary physics (constant kappa); nonzero only in the model-form alternative"}
motor:
  kv_rpm_per_v: {value: 350.0, source: "DJI 3510 motor, 350 Kv (DJI M100 spec)"}
  resistance_ohm: {value: 0.12, source: "engineering estimate: winding resistance of 35xx 350-Kv outrunners"}
  no_load_current_a: {value: 0.5, source: "engineering estimate"}
  esc_efficiency: {value: 0.95, source: "engineering estimate: DJI E-series FOC ESC"}
battery:
  cells_series: {value: 6, source: "DJI TB48D: 6S LiPo (LiHV), 22.8 V nominal"}
  capacity_ah: {value: 5.7, source: "DJI TB48D: 5700 mAh"}
  mass_kg: {value: 0.676, source: "DJI TB48D: 676 g (included in mass_kg)"}
  rated_energy_wh: {value: 129.96, source: "DJI TB48D: 5700 mAh at 22.8 V nominal = 129.96 Wh (DJI SDK documentation: 130 Wh)"}
  r0_ohm: {value: 0.042, source: "engineering estimate: ~ 7 mOhm per 5.7 Ah cell incl. BMS and connector, 6 in series"}
  r1_ohm: {value: 0.025, source: "engineering estimate: ~ 0.6 R0"}
  c1_farad: {value: 1200.0, source: "engineering estimate: RC time constant ~ 30 s"}
  cutoff_v_per_cell: {value: 3.3, source: "engineering estimate: DJI intelligent battery low-voltage protection ~ 3.4 V/cell under load, lowered by 0.1 V because the rated-energy OCV table lies ~0.1 V below the Chen shape at low charge"}
  ocv_soc:
    value: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0]
    source: "grid for the OCV table (every 5 % state of charge)"
  ocv_v_per_cell:
    value: [1.7441, 3.2951, 3.5796, 3.644, 3.6704, 3.6908, 3.7112, 3.7328, 3.7564, 3.7825, 3.8113, 3.8434, 3.8791, 3.919, 3.9635, 4.0129, 4.0678, 4.1285, 4.1955, 4.2692, 4.35]
    source: "Chen & Rincon-Mora (2006), IEEE Trans. Energy Convers. 21(2):504-511, Eq. (6) polymer Li-ion OCV fit V(s) = -1.031 exp(-35 s) + 3.685 + 0.2156 s - 0.1178 s^2 + 0.3201 s^3 (4.103 V full, 3.797 V mean), tabulated every 5 %, rescaled about full charge, v = 4.35 - 1.7985 (4.103 - V(s)), so that full charge is 4.35 V and the mean over 0-100 % SoC is 3.8 V: the table then stores the rated 129.96 Wh (capacity x nominal voltage); the rescaling is an engineering adjustment (the shape below ~10 % SoC is crude, but cut-off comes first)"
  reference_temperature_c: {value: 25.0, source: "temperature at which capacity and resistances are specified (engineering convention)"}
  capacity_temp_coeff_per_k: {value: 0.005, source: "engineering estimate: LiPo usable capacity ~ -0.5 %/K below 25 C (about 88 % at 0 C), a linear fit in the range reported for Li-polymer cells (e.g. Waag, Kabitz & Sauer 2013, Appl. Energy 102:885)"}
  capacity_factor_min: {value: 0.5, source: "engineering estimate: floor of the linear capacity fit (very cold)"}
  capacity_factor_max: {value: 1.05, source: "engineering estimate: ceiling of the linear capacity fit (warm cells give at most a few % more)"}
  resistance_activation_k: {value: 2400.0, source: "engineering estimate: Arrhenius Ea/R_gas with Ea ~ 20 kJ/mol, within the 20-50 kJ/mol range reported for Li-ion internal resistance (e.g. Waag et al. 2013); R(0 C)/R(25 C) = 2.1"}
# Choi (2026) Eqs. (3)-(9) for the M100 (Experiment 1's paper-model column). The paper gives no
# M100 values: its take-off weight from sec. 2.1, the geometry of this file, and the paper's
# small-platform efficiencies (Iris/Typhoon, sec. 2.2).
paper:
  mass_kg: {value: 2.4, source: "Choi 2026 sec 2.1: M100 take-off weight ~2.4 kg"}
  drag_coefficient: {value: 0.6, source: "this file's drag_coefficient (the paper gives none for the M100)"}
  frontal_area_m2: {value: 0.07, source: "this file's frontal_area_m2 (the paper gives none for the M100)"}
  disc_area_m2: {value: 0.3425, source: "4 x pi x 0.1651^2 (13-inch props, this file's rotor_radius_m), rounded"}
  eta_motor: {value: 0.85, source: "Choi 2026 sec 2.2 (small platforms)"}
  eta_esc: {value: 0.90, source: "Choi 2026 sec 2.2 (small platforms)"}
  eta_prop_8ms: {value: 0.80, source: "Choi 2026 sec 2.2 (Iris/Typhoon)"}
  eta_prop_16ms: {value: 0.65, source: "Choi 2026 sec 2.2 (Iris)"}
  battery_loss_factor: {value: 0.05, source: "Choi 2026 sec 2.2 Eq. (8) (Iris value)"}
  payloads_kg: {value: [0.0, 0.25, 0.5], source: "Rodrigues et al. (2021) payloads (Experiment 1)"}
