# Generic 14-kg heavy-lift octocopter as parameterised in Choi (2026) sec. 2.2.
# Each numeric value is {value, source}; "engineering estimate" marks values no public source gives.
name: octocopter
description: "Heavy-lift octocopter, Choi (2026) parameters (14 kg, 8 rotors, 12S LiPo)"
notes: |
  The paper names no airframe; everything beyond its Eq. (3)-(9) parameters is an engineering
  estimate for a ~1.1 m wheelbase, 12S heavy-lift octocopter.
  Disc area: the paper's 0.769 m^2 total is 8 rotors of radius 0.175 m (13.8-inch props). The
  geometry is feasible (adjacent hubs 0.42 m apart on a 0.55 m arm > 0.35 m disc diameter) but the
  disc loading is high for a multirotor: 179 N/m^2 empty and 242 N/m^2 with 5 kg (a DJI S1000 at
  its 11 kg maximum take-off mass on 15-inch props is ~119 N/m^2). Kept for reproduction; it makes
  this platform's induced power large (hover ~2.1 kW empty) and its minimum-power speed high.
  Feasibility (0.7 of 8 x 40 N): hover share 0.43 empty, 0.45 / 0.46 / 0.49 / 0.58 at the paper's
  0.5 / 1 / 2 / 5 kg; largest feasible payload 8.84 kg.
mass_kg: {value: 14.0, source: "Choi 2026 sec 2.2"}
n_rotors: {value: 8, source: "Choi 2026 (octocopter)"}
arm_length_m: {value: 0.55, source: "engineering estimate: ~1.1 m wheelbase so that 0.175 m discs do not overlap (adjacent hub distance 2 L sin 22.5 deg = 0.42 m)"}
rotor_radius_m: {value: 0.1750, source: "derived from Choi 2026 total disc area 0.769 m^2 / 8 = pi R^2"}
rotor_height_m: {value: 0.08, source: "engineering estimate: motor mounts above the CoM"}
rotor_azimuth_offset_deg: {value: 22.5, source: "flat octo X configuration"}
inertia_kgm2: {value: [0.65, 0.65, 1.13], source: "engineering estimate: 10 kg central box 0.4x0.4x0.2 m + 8 x 0.35 kg motor/prop point masses at 0.55 m + 1.2 kg of arms as rods"}
max_thrust_per_rotor_n: {value: 40.0, source: "engineering estimate: ~4 kgf per 14-inch prop on a 12S heavy-lift motor (tip Mach 0.46 at C_T 0.014)"}
motor_time_constant_s: {value: 0.06, source: "engineering estimate: larger rotor inertia than the 10-inch PX4 models (0.0125-0.025 s)"}
drag_coefficient: {value: 0.3, source: "Choi 2026 sec 2.2 Eq. (3)"}
frontal_area_m2: {value: 0.16, source: "Choi 2026 sec 2.2 Eq. (3)"}
max_tilt_deg: {value: 30.0, source: "engineering estimate for a heavy-lift airframe"}
max_hover_thrust_share: {value: 0.7, source: "engineering estimate: keep >= 30 % thrust for control authority"}
avionics_power_w: {value: 20.0, source: "engineering estimate: flight controller, GNSS, datalink, payload release"}
rotor:
  thrust_coefficient: {value: 0.014, source: "engineering estimate: C_T = 0.129 x C_T,APC with static C_T,APC ~ 0.11 (UIUC propeller database)"}
  solidity: {value: 0.12, source: "engineering estimate: 2 blades, sigma = 2c/(pi R)"}
  blade_cd0: {value: 0.025, source: "engineering estimate: blade profile drag giving hover FM ~ 0.68"}
  induced_power_factor: {value: 1.15, source: "Leishman, Principles of Helicopter Aerodynamics 2nd ed. (2006) sec 2.8"}
  profile_k: {value: 4.65, source: "Leishman 2006 sec 5.4 / Bramwell: K = 4.65 in (1 + K mu^2)"}
  rotor_drag_coefficient: {value: 0.0, source: "not in Choi (2026)'s parameterisation (isolated rotors, body drag only); the realistic parameter set carries the M100-learned value (rule transfer_platforms)"}
  wake_interference: {value: 0.0, source: "not in Choi (2026)'s parameterisation; the realistic parameter set carries the M100-learned value"}
  induced_mu_slope: {value: 0.0, source: "0 = primary physics (constant kappa); nonzero only in the model-form alternative"}
motor:
  kv_rpm_per_v: {value: 250.0, source: "engineering estimate: Kv such that 12S no-load speed exceeds the max-thrust speed (~8500 rpm) by ~25 %"}
  resistance_ohm: {value: 0.08, source: "engineering estimate: heavy-lift 50xx-60xx outrunner winding resistance"}
  no_load_current_a: {value: 0.8, source: "engineering estimate"}
  esc_efficiency: {value: 0.95, source: "engineering estimate (Choi 2026 uses 0.85 in its own Eq. (6))"}
battery:
  cells_series: {value: 12, source: "engineering estimate: 12S (44.4 V) is standard for 10-20 kg multirotors"}
  capacity_ah: {value: 22.0, source: "engineering estimate: two 6S 22 Ah packs in series (~5.5 kg, included in mass_kg)"}
  mass_kg: {value: 5.5, source: "engineering estimate: 2 x 6S 22 Ah LiPo ~ 2.75 kg each"}
  rated_energy_wh: {value: 976.8, source: "engineering estimate: 12S 22 Ah at 44.4 V nominal (3.7 V/cell): 22 Ah x 44.4 V"}
  r0_ohm: {value: 0.030, source: "engineering estimate: ~ 2.5 mOhm per 22 Ah cell incl. wiring, 12 in series"}
  r1_ohm: {value: 0.018, source: "engineering estimate: ~ 0.6 R0"}
  c1_farad: {value: 2500.0, source: "engineering estimate: RC time constant ~ 45 s"}
  cutoff_v_per_cell: {value: 3.2, source: "engineering estimate: loaded LiPo cut-off 3.3 V/cell, lowered by 0.1 V because the rated-energy OCV table lies ~0.1 V below the Chen shape at low charge"}
  ocv_soc:
    value: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0]
    source: "grid for the OCV table (every 5 % state of charge)"
  ocv_v_per_cell:
    value: [1.831, 3.241, 3.4997, 3.5582, 3.5822, 3.6007, 3.6192, 3.6389, 3.6604, 3.684, 3.7103, 3.7394, 3.7719, 3.8082, 3.8486, 3.8936, 3.9434, 3.9986, 4.0595, 4.1265, 4.2]
    source: "Chen & Rincon-Mora (2006), IEEE Trans. Energy Convers. 21(2):504-511, Eq. (6) polymer Li-ion OCV fit V(s) = -1.031 exp(-35 s) + 3.685 + 0.2156 s - 0.1178 s^2 + 0.3201 s^3 (4.103 V full, 3.797 V mean), tabulated every 5 %, rescaled about full charge, v = 4.2 - 1.635 (4.103 - V(s)), so that full charge is 4.2 V and the mean over 0-100 % SoC is 3.7 V: the table then stores the rated 976.8 Wh (capacity x nominal voltage); the rescaling is an engineering adjustment (the shape below ~10 % SoC is crude, but cut-off comes first)"
  reference_temperature_c: {value: 25.0, source: "temperature at which capacity and resistances are specified (engineering convention)"}
  capacity_temp_coeff_per_k: {value: 0.005, source: "engineering estimate: LiPo usable capacity ~ -0.5 %/K below 25 C (about 88 % at 0 C), a linear fit in the range reported for Li-polymer cells (e.g. Waag, Kabitz & Sauer 2013, Appl. Energy 102:885)"}
  capacity_factor_min: {value: 0.5, source: "engineering estimate: floor of the linear capacity fit (very cold)"}
  capacity_factor_max: {value: 1.05, source: "engineering estimate: ceiling of the linear capacity fit (warm cells give at most a few % more)"}
  resistance_activation_k: {value: 2400.0, source: "engineering estimate: Arrhenius Ea/R_gas with Ea ~ 20 kJ/mol, within the 20-50 kJ/mol range reported for Li-ion internal resistance (e.g. Waag et al. 2013); R(0 C)/R(25 C) = 2.1"}
paper:
  mass_kg: {value: 14.0, source: "Choi 2026 sec 2.2"}
  drag_coefficient: {value: 0.3, source: "Choi 2026 sec 2.2 Eq. (3)"}
  frontal_area_m2: {value: 0.16, source: "Choi 2026 sec 2.2 Eq. (3)"}
  disc_area_m2: {value: 0.769, source: "Choi 2026 sec 2.2 Eq. (4)"}
  eta_motor: {value: 0.75, source: "Choi 2026 sec 2.2 Eq. (6)"}
  eta_esc: {value: 0.85, source: "Choi 2026 sec 2.2 Eq. (6)"}
  eta_prop_8ms: {value: 0.70, source: "Choi 2026 sec 2.2"}
  eta_prop_16ms: {value: 0.50, source: "Choi 2026 sec 2.2"}
  battery_loss_factor: {value: 0.10, source: "Choi 2026 sec 2.2 Eq. (8)"}
  payloads_kg: {value: [0.5, 1.0, 2.0, 5.0], source: "Choi 2026 sec 2.2 (Experiment 2 payloads)"}
