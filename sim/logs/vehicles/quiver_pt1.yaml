# Arrow Air Project Quiver PT1: an 18 kg-class heavy-lift quadrotor (ArduCopter 4.5.7, Pixhawk 6X,
# 4 x Hobbywing XRotor X6 Plus integrated arms, Tattu 14S 30 Ah LiHV). The base file for
# calibrating on its flight-test logs (`uav-energy calibrate --platform-file`, README "Your own
# vehicle"); kept here, not among the shipped platforms of sim/vehicle/platforms/.
# Sources: "Arrow Air, Project Quiver", github.com/Arrow-air/project-quiver (CERN-OHL-S v2):
# docs/Engineering-Reports/PT1-Engineering-Report.md (April 2025; "report" below, section numbers),
# task-grant-bounty/pt1/avionics/0001-cg-inertia-matrix/information-note.md ("inertia note"),
# flight-test/PT1/parameters.param ("params") and the flight-test-001 logs.
# "engineering estimate" marks values no source gives; "not confirmed" marks what we could not
# check against a primary source (e.g. the X6 Plus data sheet, which could not be read offline).
name: quiver_pt1
description: "Arrow Air Project Quiver PT1 heavy-lift quadrotor, 24-inch rotors, Tattu 14S 30 Ah (base file for calibration from its logs)"
notes: |
  Mass: the report's "no payload configuration" of 18 kg (sec. 5; the inertia note's Case 1 is
  18 kg too). The report's own subsystem estimate (sec. 8.1, Table 5: 8.9 kg) plus the battery
  (sec. 6: 11.2 kg) gives 20.1 kg, so the flown mass may be up to ~2 kg higher: not confirmed;
  `uav-energy calibrate` takes the mass from --mass-kg and never fits it. MTOW 25 kg (sec. 2.2).
  Propulsion (report sec. 6, Table 1): Hobbywing XRotor X6 Plus integrated motor/ESC/24-inch
  propeller, 11.822 kg maximum thrust and 51.8 A maximum current per arm, 12-14S. The motor's Kv,
  winding resistance and no-load current are not in the report and the manufacturer's data sheet
  could not be read offline: engineering estimates, not confirmed. The logs' current is the sum of
  the four ESCs' telemetry currents (params BATT_MONITOR 9), so the avionics load is not in the
  logged power; the avionics value below is an estimate the logs cannot check.
  Hover check (ESC telemetry, flight-test-001 logs 80, 83, 87): ~4070 rpm, ~17-19 A per ESC at
  50-56 V, i.e. ~3.9-4.0 kW electrical at 18 kg, against 1.5 kW ideal induced power at
  rho = 1.03 kg/m^3 (1395 m, 18 C): figure of merit x motor/ESC efficiency ~0.39.
mass_kg: {value: 18.0, source: "PT1 Engineering Report sec. 5 (no payload configuration: propulsion, avionics and battery, 18 kg) and the cg/inertia information note Case 1 (18 kg); the report's Table 5 + battery give 20.1 kg (not confirmed which was flown)"}
n_rotors: {value: 4, source: "PT1 Engineering Report sec. 1 (quadcopter layout); params FRAME_CLASS 1 (quad), log message 'Frame: QUAD/X'"}
arm_length_m: {value: 0.60, source: "engineering estimate, not confirmed: chassis half-diagonal ~0.26 m (the 251 x 333 mm battery, report sec. 6, sits inside it) + the 0.30 m carbon arm (report sec. 8.2) + ~0.04 m motor mount; consistent with the unfolded 95 cm x 95 cm footprint (report sec. 8.1) read as hub spacing plus a motor"}
rotor_radius_m: {value: 0.3048, source: "PT1 Engineering Report sec. 6 Table 1: Hobbywing XRotor X6 Plus with its 24-inch propeller (0.6096 m diameter)"}
rotor_height_m: {value: -0.034, source: "cg/inertia information note Case 1: CG at z = +3.36 cm above the centre of thrust (origin), so the rotor plane is 3.4 cm below the CG"}
rotor_azimuth_offset_deg: {value: 45.0, source: "X configuration (params FRAME_TYPE 1 = X; log 'Frame: QUAD/X')"}
inertia_kgm2: {value: [1.240, 1.225, 2.171], source: "cg/inertia information note Case 1 (Onshape model, 18 kg, no payload): Ixx 1.2402e7, Iyy 1.225e7, Izz 2.1709e7 g cm^2 (products of inertia < 0.4 % neglected)"}
max_thrust_per_rotor_n: {value: 115.9, source: "PT1 Engineering Report sec. 6 Table 1: Hobbywing XRotor X6 Plus maximum thrust 11.822 kg (x 9.80665 m/s^2); system thrust 47.288 kg"}
motor_time_constant_s: {value: 0.08, source: "engineering estimate: 24-inch rotors, about twice the 13-inch M100's 0.04 s"}
drag_coefficient: {value: 0.8, source: "engineering estimate: bluff chassis with battery enclosure, landing-gear tubes, gimbal and four motor arms"}
frontal_area_m2: {value: 0.22, source: "engineering estimate: chassis and battery enclosure ~0.40 x 0.25 m, arms and motors ~0.95 x 0.08 m, landing gear and gimbal ~0.05 m^2 (overall height 68 cm, report sec. 8.1): C_d A ~0.18 m^2"}
max_tilt_deg: {value: 30.0, source: "params ANGLE_MAX 3000 (centidegrees)"}
max_hover_thrust_share: {value: 0.7, source: "engineering estimate: keep >= 30 % thrust for control authority (the report's power margin at 22 kg is ~30 %, sec. 5.2)"}
avionics_power_w: {value: 25.0, source: "engineering estimate, not measured (the logged current is the ESCs' sum): Pixhawk 6X, two GNSS receivers, radar altimeter, SIYI HM30 air unit, SIYI A8 gimbal camera, power PCB (report sec. 7.2) ~20-30 W"}
rotor:
  thrust_coefficient: {value: 0.0087, source: "measured in the flight-test-001 logs (not fitted): median ESC telemetry speed in hover ~4070 rpm (logs 80, 83, 87) at the report's 18 kg, rho = 1.03 kg/m^3 (1395 m, 18 C, test card 001): C_T = T / (rho A (Omega R)^2) = 44.1 N / (1.03 x 0.292 m^2 x (426 rad/s x 0.3048 m)^2)"}
  solidity: {value: 0.09, source: "engineering estimate: 2 blades, mean chord ~43 mm on a 24-inch propeller, sigma = 2c/(pi R)"}
  blade_cd0: {value: 0.02, source: "engineering estimate: carbon-fibre propeller profile drag (M100 file: 0.022)"}
  induced_power_factor: {value: 1.15, source: "Leishman, Principles of Helicopter Aerodynamics 2nd ed. (2006) sec 2.8"}
  profile_k: {value: 4.65, source: "Leishman 2006 sec 5.4 / Bramwell: K = 4.65 in (1 + K mu^2)"}
  rotor_drag_coefficient: {value: 1.0, source: "literature synthesis (prior): c = 0.7-2.1 for small rotors (sim/vehicle/platforms/SOURCES.md, m100.yaml); no PT1 value"}
  wake_interference: {value: 0.0, source: "0: the primary physics of the calibration is the advance-ratio variant (induced_mu_slope)"}
  induced_mu_slope: {value: 0.0, source: "prior 0 (constant kappa); the M100's learned slope (Experiment 1) is another rotor's and is not transferred"}
motor:
  kv_rpm_per_v: {value: 180.0, source: "engineering estimate, not confirmed: X6 Plus-class 6215 motor for 24-inch props on 12-14S (the report gives no Kv); consistent with ~4070 rpm hover at ~53 V (back-EMF 23 V) and 51.8 A maximum"}
  resistance_ohm: {value: 0.08, source: "engineering estimate, not confirmed: winding resistance of 62xx 180-Kv outrunners"}
  no_load_current_a: {value: 1.0, source: "engineering estimate, not confirmed"}
  esc_efficiency: {value: 0.95, source: "engineering estimate: integrated FOC ESC (X6 Plus)"}
battery:
  cells_series: {value: 14, source: "PT1 Engineering Report sec. 6: Tattu 14S HV 30000 mAh smart battery, 14S1P"}
  capacity_ah: {value: 30.0, source: "PT1 Engineering Report sec. 6: 30,000 mAh nominal (0.2C, 4.3-3.0 V); params BATT_CAPACITY 30000 in most logs (5100 in logs 77-81)"}
  mass_kg: {value: 11.2, source: "PT1 Engineering Report sec. 6: 11,200 +- 300 g (included in mass_kg)"}
  rated_energy_wh: {value: 1596.0, source: "PT1 Engineering Report sec. 6: 53.2 V nominal (3.8 V/cell) x 30 Ah"}
  r0_ohm: {value: 0.015, source: "engineering estimate: the report's 9 +- 3.5 mOhm (1 kHz AC, sec. 6) is below the DC pulse resistance, which is typically ~1.5x it for large LiPo packs; plus connector and harness"}
  r1_ohm: {value: 0.009, source: "engineering estimate: ~0.6 R0"}
  c1_farad: {value: 3300.0, source: "engineering estimate: RC time constant ~30 s"}
  cutoff_v_per_cell: {value: 3.3, source: "PT1 Engineering Report sec. 6: discharge cut-off 3.3 V/cell at >= 0.5C"}
  ocv_soc:
    value: [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0]
    source: "grid for the OCV table (every 5 % state of charge)"
  ocv_v_per_cell:
    value: [1.7441, 3.2951, 3.5796, 3.644, 3.6704, 3.6908, 3.7112, 3.7328, 3.7564, 3.7825, 3.8113, 3.8434, 3.8791, 3.919, 3.9635, 4.0129, 4.0678, 4.1285, 4.1955, 4.2692, 4.35]
    source: "the LiHV table of m100.yaml (Chen & Rincon-Mora 2006 Eq. (6), rescaled to 4.35 V full and 3.8 V mean): the Tattu pack is LiHV with 4.35 V/cell maximum charge (60.9 V, report sec. 6) and 3.8 V/cell nominal, so the table stores the rated 1596 Wh"
  reference_temperature_c: {value: 25.0, source: "temperature at which capacity and resistances are specified (engineering convention)"}
  capacity_temp_coeff_per_k: {value: 0.005, source: "engineering estimate (as m100.yaml): LiPo usable capacity ~ -0.5 %/K below 25 C"}
  capacity_factor_min: {value: 0.5, source: "engineering estimate: floor of the linear capacity fit (very cold)"}
  capacity_factor_max: {value: 1.05, source: "engineering estimate: ceiling of the linear capacity fit"}
  resistance_activation_k: {value: 2400.0, source: "engineering estimate (as m100.yaml): Arrhenius Ea/R_gas with Ea ~ 20 kJ/mol"}
