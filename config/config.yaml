# Pipeline configuration. Validated against workflow/schemas/config.schema.yaml at start-up.
# Override any key on the command line, e.g.  snakemake --cores 2 --config dataset='{mirror: /path}'

# true: no shortcut anywhere (every closed-loop mission of Experiments 2-3 flown in full, the
# reference of exp2.steady_cruise):  snakemake --cores 2 --config exact=True
exact: false

dataset:
  # Rodrigues et al. (2021), "Data Collected with Package Delivery Quadcopter Drone",
  # Carnegie Mellon University, figshare article 12683453, DOI 10.1184/R1/12683453. CC BY 4.0.
  figshare_article: 12683453
  api_url: "https://api.figshare.com/v2/articles/12683453"
  files: ["parameters.csv", "flights.zip", "README.txt"]
  # Files a usable copy must contain (README.txt is documentation only; the offline mirror lacks it).
  required_files: ["parameters.csv", "flights.zip"]
  # Offline mirror with a SHA256SUMS file. Used when the figshare API is unreachable, or always when
  # `source` is "mirror". The environment variable UAV_ENERGY_MIRROR overrides this path.
  mirror: "../shared/data/rodrigues"
  # "auto": figshare first, mirror on network failure; "figshare": never fall back; "mirror": offline only.
  source: "auto"
  timeout_s: 20

paths:
  raw: "data/raw"
  processed: "data/processed"
  resources: "resources"           # intermediate files of the experiments (not tracked)
  results: "results"
  logs: "logs"

# Figure settings of every rule that draws one (data, Experiments 1-3, the external check).
figures:
  dpi: 200                         # PNG resolution (dots per inch); report.min_png_dpi is the floor

data:
  # Flights plotted as example time series in results/data/: route R1, 0 g, 25 m at 4, 8, 12 m/s.
  example_flights: [8, 124, 171]
  # Phase segmentation (method and evidence in sim/data/README.md). Powers observed in this
  # dataset: logger only ~0-5 W, motors idling on the ground ~50-60 W, hover ~400-500 W.
  phases:
    airborne_power_w: 200.0          # above: motors at flight thrust (airborne window)
    motors_on_power_w: 20.0          # above (on the ground): motors spinning -> "ground"
    min_airborne_s: 2.0              # shorter power bursts are not a flight
    cruise_speed_fraction: 0.8       # cruise: ground speed >= this x programmed speed
    cruise_reference_s: 5.0          # cruise height = median over this first/last part of cruise
    altitude_tolerance_m: 2.0        # take-off ends / landing starts within this of cruise height
    altitude_tolerance_fraction: 0.1 # ... or this fraction of it, whichever is smaller
    min_leg_s: 3.0                   # straight cruise legs shorter than this are ignored
  # Anemometer angle convention (see sim/data/README.md): angle = direction the apparent wind
  # blows FROM, clockwise from true north (frame: world), rotated by offset_deg (-15 deg:
  # magnetic declination at Pittsburgh, about -9 deg in 2019, plus mounting misalignment).
  # These values are the single source; rule wind_convention re-derives the best convention
  # from the route flights and fails if it is not this one (offset within offset_check_deg).
  anemometer:
    frame: world
    sense: cw
    offset_deg: -15.0
    offset_check_deg: 3.0
  qc:
    max_sample_gap_s: 1.0            # 5x the nominal 0.2 s sampling interval
    # Current-sensor offset with motors off spans -0.33..+0.9 A in this dataset (idle samples).
    negative_current_tolerance_a: 0.5
    # 6S LiHV pack (DJI TB47D/TB48D, 22.8 V nominal, 26.1 V full charge = 4.35 V/cell);
    # 18 V = 3.0 V/cell under load.
    voltage_range_v: [18.0, 26.1]
    # Load steps sag the voltage by up to 2.9 V between samples (0 -> 40 A across the pack's
    # ~0.07 ohm); a larger step is a glitch.
    max_voltage_step_v: 3.5
    max_current_a: 60.0              # well above the highest hover/cruise draw of an M100
    max_gps_step_m: 5.0              # 22 m/s (M100 maximum speed) x ~0.2 s
    # Start times in parameters.csv known to be mis-logged (dataset mirror README).
    mislogged_start_flights: [108, 112, 150, 173]
  floor:
    # Empirical floor: each route flight predicted by the mean of the other route flights of its
    # group. Primary grouping and the secondary one.
    # The route is part of "the same mission": R6 is 1.8x as long as R1 (sim/data/README.md).
    group_by: [route, speed_ms, payload_g, altitude_m]
    secondary_group_by: [route, speed_ms, payload_g]
    # Flights whose log misses part of the mission are left out of the floor (and counted).
    exclude_flags: [log_starts_airborne, log_ends_airborne, no_cruise, motors_never_on]

report:
  title: "Energy use of multirotor delivery drones: a reproducible re-analysis of Choi (2026) against real flight telemetry"
  short_title: "uav-energy: re-analysis of Choi (2026)"
  author: "The uav-energy contributors"
  # Title and scope statement are text only: every number in the report is generated from the
  # result files (the abstract continues with sentences written by the sections).
  abstract_intro: >-
    We re-analyse the energy use of multirotor delivery drones studied by Choi (2026), starting from
    the public telemetry of a DJI Matrice 100 (Rodrigues et al., 2021), with a pipeline that
    regenerates every number, table and figure of this report from the raw data.
  # A4 page margin (mm). Text width = 210 mm - 2 * margin_mm; figures print at their natural
  # width (PNG pixels / stored dpi), at most the text width.
  margin_mm: 20
  # Minimum resolution of a PNG figure at its printed width; lower-resolution PNGs are refused.
  min_png_dpi: 200
  # Targets the report checks the results against and states as met or not (issues 9 and 16).
  targets:
    # replay MAPE at least this far (%) below the duration x payload regression's
    replay_below_regression_pct: 20.0
    # planning MAPE at most this factor x the condition-mean floor (leave-one-out), per payload
    planning_floor_factor: 1.0
    # every cruise (payload, speed) bin and every hover bin: median model power within +-this %
    power_shape_pct: 3.0
    # DJI's published M100 flight times: predicted within +-this % in every case
    manufacturer_pct: 10.0
    # |correlation| of two fitted parameters above which the fit table lists the pair
    strong_correlation: 0.8

# Experiment 1: held-out validation on the DJI Matrice 100 route flights (Choi 2026 Table 2,
# Figure 1). Method and evidence: sim/experiments/exp1/README.md.
exp1:
  # The vehicle that flew the flights (the instrumented research M100, 3.71 kg; its file's
  # paper: block, inherited from m100, feeds the paper-model column) and the stock platform the
  # planner's calibration file is written for (the efficiencies transfer, the mass does not).
  platform: m100_rodrigues
  planner_platform: m100
  # null = every eligible route flight; a list restricts to those ids (smoke runs).
  flights: null
  # (Flights whose log misses part of the mission cannot be replayed: data.floor.exclude_flags.)
  # Grouped K-fold: a group is one flight condition (speed, payload, altitude).
  folds: {k: 5, seed: 2026}
  # Held-out flights of each fold are simulated in this many Snakemake jobs (per mode); one job
  # per fold and mode since the closed loop flies a batch in one compiled step per control step
  # (a job's start-up, ~2 s, was most of its time). Results do not depend on it.
  batches_per_fold: 1
  # Validation modes: replay = the log's timing and mean wind; plan = what a planner knows
  # (route, programmed speed/altitude, payload, the autopilot's learned timing) with the mean
  # measured wind; plan_calm = the same without wind.
  modes: [replay, plan, plan_calm]
  # Base of the per-flight seeds (CRC32 of "exp1:<seed>:<flight>").
  seed: 0
  replay:
    tolerance_m: 5.0               # RDP tolerance of the cruise track (GPS noise ~1-2 m)
    horizontal_accel_ms2: 2.0      # measured: 0.2 -> 0.8 x speed on the first leg, flights 8/14/80/171
    vertical_accel_ms2: 3.0        # PX4 MPC_ACC_DOWN_MAX default (vertical phases are long: weak effect)
    idle_after_s: 2.0              # motors-off tail of the simulated log (not counted)
    relative_humidity_pct: 60.0    # not logged; engineering estimate
    min_altitude_m: 1.0
    # Temperature (not logged): diurnal cycle between the month's mean daily minimum (06:00) and
    # maximum (15:00) at the flight's local start time. Monthly values for Pittsburgh from
    # secondary climate pages (weather2visit.com max, world-guides.com min; the NOAA 1991-2020
    # monthly table could not be read offline: sim/vehicle/platforms/SOURCES.md); constant_c for
    # other months and for model: constant (the sensitivity run uses it).
    climate:
      model: diurnal
      constant_c: 22.0
      monthly_max_c: {4: 16.0, 5: 21.8, 6: 26.3, 7: 28.4, 8: 27.4, 9: 23.9, 10: 17.4}
      monthly_min_c: {4: 4.0, 5: 9.0, 6: 14.0, 7: 16.0, 8: 16.0, 9: 12.0, 10: 6.0}
      min_hour: 6.0
      max_hour: 15.0
  fit:
    grid_s: 2.0                    # measured states resampled every 2 s (energy-preserving means)
    # primary physics variant (wake | advance_ratio | none): advance_ratio has the lowest held-out
    # state-replay MAPE and no parameter at a bound (results/exp1/physics_variants.csv)
    physics: advance_ratio
    # The alternatives fitted for the model-form spread of Experiments 2-3.
    variants: [wake, advance_ratio, none]
    figure_of_merit: [0.45, 0.80]  # hover FM range of small rotors (SOURCES.md): bounds the rotor factor
    bounds:
      rotor_drag_coefficient: [0.0, 3.0]   # c in H = c T mu; literature c = 0.7-2.1
      drag_area_m2: [0.005, 0.3]           # body C_d A
      package_drag_area_m2: [0.0, 0.05]    # parcel box (USPS Small Flat Rate Box ~0.02 m^2 frontal)
      avionics_power_w: [10.0, 35.0]       # flight controller, datalink, logger: ~15-25 W
      wake_interference: [0.0, 2.0]        # 2 = the fully developed wake (momentum theory)
      induced_mu_slope: [0.0, 10.0]
    x0: {rotor_drag_coefficient: 1.0, drag_area_m2: 0.05, package_drag_area_m2: 0.0, avionics_power_w: 20.0, wake_interference: 0.5, induced_mu_slope: 1.0}
    priors:
      avionics_power_w: [20.0, 5.0]        # component estimate (m100_rodrigues.yaml), mean and sd
    tilt_scale: 0.01               # tilt residual unit (tan of the tilt; ~0.6 deg)
    steady: {accel_ms2: 0.3, vz_ms: 0.5}  # steady cruise samples: |a_h| and |v_z| below these
  # The validated envelope (rule exp1_envelope, results/exp1/envelope.csv): airspeed, advance
  # ratio and wind are bounded above by this quantile of the steady cruise legs (flights), not by
  # the single fastest leg; the vehicle quantities by their range over the flights.
  envelope: {upper_quantile: 0.95}
  # The validated envelope (rule exp1_envelope, results/exp1/envelope.csv): airspeed, advance
  # ratio and wind are bounded above by this quantile of the steady cruise legs (flights), not by
  # the single fastest leg; the vehicle quantities by their range over the flights.
  envelope: {upper_quantile: 0.95}
  # DJI's published M100 flight times against the learned efficiencies (stock masses and packs,
  # hover at sea level, 25 C; sim.experiments.exp1.manufacturer): time to cut-off and to this
  # reserve; a second prediction with this avionics load (the calibration's prior mean, without
  # the instrumented vehicle's logging kit) beside the calibrated one.
  manufacturer: {reserve: 0.1, avionics_w: 20.0}
  # Peer models (sim/models/peers): the platform file their vehicle constants (mass, rotors,
  # drag area) come from; null = exp1.platform. The flown vehicle is m100_rodrigues.
  peers: {platform: null}
  stats:
    tost_margin_pct: 5.0           # equivalence margin: +-5 % of the mean real energy
    n_boot: 2000
    seed: 0
  # Choi (2026) Eqs. (3)-(9) for the M100: the paper: block of sim/vehicle/platforms/m100.yaml.

# Experiment 2: energy-optimal cruise speed (Choi 2026 sec. 2.2 and 3.2, Table 4, Figure 2).
# Closed-loop MuJoCo missions (model "sim") and the paper's Eqs. (3)-(9) (model "paper").
exp2:
  # Missions per Snakemake job, flown as one lockstep batch (sim.flight.runner.simulate_batch):
  # Python is paid once per control step for the whole batch (python -m sim.bench), and each
  # job pays ~2 s of start-up; 128 leaves 2-3 jobs per experiment and parameter set to balance
  # over the cores. Results do not depend on it.
  batch_size: 128
  # Choi 2026 sec. 2.2: 5 km straight line. The altitude is not stated there; 50 m is one of the
  # M100 test altitudes (sec. 2.1.1). Heading 0 = north (only matters with wind).
  # power_dt_s: the power chain is solved at the 10 Hz log rate rather than every 20 ms control
  # step: Eq. (1) over the 10 Hz log is unchanged (the electrical power does not depend on the
  # battery state; measured difference 0.0000 % on 6 missions, 2-16 m/s, SoC within 1e-4) and
  # a mission costs 0.55-0.83x the wall time (sim.flight.runner.SimConfig.power_dt_s).
  mission: {distance_m: 5000.0, altitude_m: 50.0, heading_deg: 0.0, power_dt_s: 0.1}
  # Choi 2026 sec. 2.2 (25 C; RH not stated, 50 % as its reference scenario in sec. 2.3).
  environment: {temperature_c: 25.0, relative_humidity_pct: 50.0}
  # The paper model uses the paper's rho = 1.225 kg/m^3 (sec. 2.2; sim.models.paper.PAPER_RHO)
  # although its own moist-air formula gives ~1.18 at 25 C, 50 % RH.
  # Lists (not mappings) so that an overlay config (config/smoke.yaml) replaces them whole.
  cases:                # Choi 2026 sec. 2.2
    - {platform: iris, payloads_kg: [0.1, 0.3, 0.5]}
    - {platform: typhoon_h480, payloads_kg: [0.5, 1.0, 2.0]}
    - {platform: octocopter, payloads_kg: [0.5, 1.0, 2.0, 5.0]}
    # The instrumented M100 of Experiment 1 with its own calibration (realistic set only: it is
    # not one of the paper's platforms): the model's optimum on the vehicle that flew.
    - {platform: m100_rodrigues, payloads_kg: [0.0, 0.25, 0.5], parameter_sets: [realistic]}
  speeds: {min_ms: 2.0, max_ms: 16.0, step_ms: 1.0}
  # Parameter sets flown by Experiments 2 and 3 (sim.experiments.exp23.points.PARAMETER_SETS):
  # paper = the platform files (Choi 2026's parameters); realistic = Experiment 1's M100
  # efficiencies transferred to each platform (rule transfer_platforms).
  parameter_sets: [paper, realistic]
  # How the M100's blade profile drag transfers to other rotors: Cd0 ~ Re^-n (0.2: turbulent
  # skin friction; sim.experiments.exp23.transfer).
  # Airframe drag area of the realistic set: C_d A ~ m^(2/3) (geometric similarity) from an
  # anchor: measured = the bare airframe of the 3DR Iris+ (rotors not running, 0 deg pitch,
  # 6.1 m/s) in NASA's 7x10 ft tunnel, Russell et al. 2016 Fig. 30 (0.23 ft^2; seen only in a
  # third-party digitisation, +-15 %, /work/notes/drag_data.md -> SOURCES.md); the Solo and the
  # Phantom 3 measure 0.021 and 0.020 m^2. m100 = the M100's fitted C_d A at its mass. The
  # other anchor is one more member of the model-form band.
  transfer:
    reynolds_exponent: 0.2
    drag_area:
      anchor: measured
      exponent: 0.6667
      measured:
        cda_m2: 0.0214
        mass_kg: 1.27
        source: "3DR Iris+ bare airframe, NASA Ames 7x10 ft tunnel (Russell, Jung, Willink & Glasner 2016, Fig. 30, third-party digitisation)"
  # Closed-loop speeds above the grid (rule exp2_beyond), up to this fraction of each platform's
  # maximum level airspeed and at most max_ms, so that every optimum we report is interior.
  # Then, while a curve's lowest energy is still its fastest flown point, one more speed every
  # extend_step_ms up to extend_fraction_of_max (an optimum still there is "at the flown limit").
  # Experiment 3 flies the same above its grid in every scenario's wind (rule exp3_beyond).
  speeds_beyond:
    {step_ms: 2.0, fraction_of_max: 0.9, max_ms: 40.0, extend_step_ms: 1.0, extend_fraction_of_max: 0.97}
  # Every point is flown once with the pack's capacity x this (the paper ignores capacity);
  # feasibility with the real pack is decided by replaying it on the flown power
  # (sim/experiments/exp23/run.py).
  capacity_factor: 10.0
  # Steady-cruise window (sim/experiments/exp23/shortcut.py): a point without turbulence flies
  # its cruise cut to settle_s + window_s and the rest of the cruise is extended at the window's
  # power (the closed loop is in steady state there: a window that is not is flown in full).
  # 120 s to settle: the heavy octocopter's velocity integrals need it (after 60 s its windows
  # are not yet steady to 2e-6). Measured against full flights of every point of Experiments
  # 2-3: README (Shortcuts). null (or exact: True) = every cruise in full.
  steady_cruise: {settle_s: 120.0, window_s: 30.0}
  # (a) Closed-loop turbulence Monte Carlo: Dryden (MIL-F-8785C) light turbulence; sigma
  # 0.75 m/s is mid-range of "light" at low altitude (MIL-F-8785C fig. 11: ~0.5-1 m/s).
  # Draws are whole curves on a reduced speed grid (low speeds cost the most wall time).
  turbulence:
    sigma_ms: 0.75
    draws: 2
    speeds: [4.0, 8.0, 12.0, 16.0]
  # (b) Platform parameter uncertainty (relative 1-sigma, normal draws) propagated through the
  # quasi-steady mission energy of the same physics (trim power in cruise + closed-loop
  # non-cruise phases scaled by hover power); checked against the closed loop at the nominal
  # points (results/exp2/quasi_steady_check.csv).
  parameter_mc:
    draws: 200
    seed: 20260513
    relative_sigma:
      sim:
        drag_coefficient: 0.15        # body Cd from geometry, no wind-tunnel data (platform YAMLs)
        mass_kg: 0.03                 # published take-off masses vary by battery/config ~3 %
        motor.resistance_ohm: 0.10    # datasheet tolerance of winding resistance ~10 %
        rotor.blade_cd0: 0.15         # blade profile drag coefficient, generic airfoil value
        rotor.induced_power_factor: 0.05  # kappa 1.10-1.20 range in Leishman (2006) ch. 3
        avionics_power_w: 0.20        # engineering estimate of the base load
      paper:
        drag_coefficient: 0.15
        mass_kg: 0.03
        eta_motor: 0.05               # BLDC efficiency range quoted by the paper's refs [14,15]
        eta_prop_8ms: 0.05
        eta_prop_16ms: 0.05
  # (c) Realistic set: the calibration's own uncertainty (sim/experiments/exp23/calibration_band.py):
  # draws of the all-flights fit's Jacobian covariance + the grouped jackknife of the fold fits
  # (results/exp1/fit_covariance.csv, fit_parameters.csv), truncated to the fit's bounds, each
  # transferred to every platform and flown through the quasi-steady mission energy on a dense
  # speed range up to its own maximum level airspeed. The spreads are the fit's, not assumed.
  calibration_band: {draws: 200, seed: 20260520, speed_step_ms: 0.25}
  # Table 4 extension: for Typhoon/Octocopter the optimum sits at the 16 m/s grid edge, so the
  # unconstrained optimum is added from the quasi-steady model of the same physics, searched up
  # to the platform's tilt/thrust limit (sim/experiments/exp23/extended.py). max_speed_ms only bounds
  # the search (a hit is reported as "search bound"); step_ms is the coarse search grid.
  extended: {max_speed_ms: 80.0, step_ms: 0.25}

# Experiment 3: environmental penalties (Choi 2026 sec. 2.3 and 3.3, Table 3, Figure 3).
exp3:
  batch_size: 128                  # as exp2.batch_size
  # Mission and pack scaling are Experiment 2's (exp2.mission, exp2.capacity_factor): the calm
  # baselines are Experiment 2's missions.
  cases:                # Choi 2026 Figure 3 / Table 3
    - {platform: iris, payloads_kg: [0.5]}
    - {platform: typhoon_h480, payloads_kg: [1.0]}
    - {platform: octocopter, payloads_kg: [5.0]}
  speeds: {min_ms: 2.0, max_ms: 16.0, step_ms: 1.0}
  baseline: baseline
  # Choi 2026 sec. 2.3; wind in the mission frame (head = against the flight direction).
  scenarios:
    - {name: baseline, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 0.0, wind_direction: calm}
    - {name: head_5, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 5.0, wind_direction: head}
    - {name: tail_5, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 5.0, wind_direction: tail}
    - {name: cross_5, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 5.0, wind_direction: cross}
    - {name: head_10, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 10.0, wind_direction: head}
    - {name: tail_10, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 10.0, wind_direction: tail}
    - {name: cross_10, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 10.0, wind_direction: cross}
    - {name: cold_dry_head_5, temperature_c: 0.0, relative_humidity_pct: 50.0, wind_ms: 5.0, wind_direction: head}
    - {name: hot_humid_head_5, temperature_c: 40.0, relative_humidity_pct: 80.0, wind_ms: 5.0, wind_direction: head}
  # Energy-optimal speed vs along-track wind (+ tail, - head). Points equal to a named scenario
  # (0, +-5, +-10) are shared with it; the others cost a curve each on `speeds`. Step 5 m/s:
  # every scan point is a named scenario, so the scan costs no extra flights (the 2.5 m/s
  # scan added 168 missions, ~40 % of Experiment 3's wall time).
  wind_scan:
    min_ms: -10.0
    max_ms: 10.0
    step_ms: 5.0
    speeds: {min_ms: 3.0, max_ms: 16.0, step_ms: 1.0}
# Evidence beyond the calibration envelope (issue 20 sec. 3; rule exp2_external,
# sim/experiments/exp23/external.py): the Iris parameter sets against published power-vs-speed
# data of a 3DR IRIS to 15 m/s and a current sweep to 16 m/s (workflow/resources/external/,
# provenance and licences in its README). Nothing is fitted to the data. Their mass, speed
# type (air/ground) and wind are unknown: the mass is a declared nuisance (the bracket below,
# the platform file's own mass, and the mass at which the model's hover power equals the
# hover power of `hover_match`, the only thing matched).
external:
  platform: iris
  # 1.28 kg: 3DR Iris+ with battery (1.282 kg retail spec via a third party; NASA's nominal
  # 2.8 lb = 1.27 kg); 1.9 kg: a camera-carrying IRIS whose hover needs ~220 W (iris.yaml notes
  # ~224 W at 1.9 kg in the paper set). The platform file's 1.4 kg is added to these.
  masses_kg: [1.28, 1.9]
  hover_match: difranco2016_authorfit
  # the summary's high-speed metrics use the data above this speed (m/s): the steady-cruise
  # airspeed the M100 calibration flights reach (issue 20: ~11 m/s at mu < ~0.14); the rows
  # carry their own evidence class against results/exp1/envelope.csv
  above_ms: 11.0
  # the authors' polynomial is compared on its domain at this step (m/s)
  fit_step_ms: 0.5
  # conditions of the external tests are not stated: Experiment 2's reference air at the site
  environment: {temperature_c: 25.0, relative_humidity_pct: 50.0, altitude_m: 0.0}
  # wind nuisance (results/exp2/external_summary.csv, *_wind columns): the model's ratio as the
  # data would show it if their speeds were ground speeds on out-and-back legs in a steady
  # along-track wind of this speed (m/s; 3 m/s: a light breeze, Beaufort 2); 0 = off
  wind_nuisance_ms: 3.0
  # state of charge at which the model's battery converts power to current (Chang's sweep)
  battery_soc: 0.5
  # least energy per metre of steady cruise: searched from min_ms up to the level-flight limit
  # (at most max_ms) on a step_ms grid, then refined; within_pct: the flat range reported
  per_metre: {min_ms: 1.0, max_ms: 30.0, step_ms: 0.25, within_pct: 1.0}
  # speeds of the term split and the sensitivities (results/exp2/external_terms.csv)
  term_speeds_ms: [12.0, 13.5, 15.0]
  # the model's curves (results/exp2/external_curves.csv, the figure): 0 .. max_ms
  curves: {max_ms: 20.0, step_ms: 0.25}
