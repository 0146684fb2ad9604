# JSON schema of the pipeline configuration (config/config.yaml); every key has a description.
# Validated by the Snakefile at start-up; tests/test_config.py checks that every key is described.
$schema: https://json-schema.org/draft/2020-12/schema
title: uav-energy pipeline configuration
type: object
additionalProperties: true
required:
- dataset
- paths
- figures
- data
- report
properties:
  exact:
    type: boolean
    description: 'true: no shortcut anywhere: every closed-loop mission of Experiments 2-3 is flown
      in full (exp2.steady_cruise off); the reference the shortcut is validated against.'
  dataset:
    type: object
    additionalProperties: false
    required:
    - figshare_article
    - api_url
    - files
    - required_files
    - mirror
    - source
    - timeout_s
    properties:
      figshare_article:
        type: integer
        minimum: 1
        description: figshare article id of the dataset.
      api_url:
        type: string
        pattern: ^https?://
        description: figshare API v2 URL of the article (file list, download URLs, md5).
      files:
        type: array
        items:
          type: string
        minItems: 1
        uniqueItems: true
        description: Files to fetch from figshare.
      required_files:
        type: array
        items:
          type: string
        minItems: 1
        uniqueItems: true
        description: Files a usable copy must contain (figshare or mirror).
      mirror:
        type:
        - string
        - 'null'
        description: Offline mirror folder with SHA256SUMS (relative to the repository root); UAV_ENERGY_MIRROR
          overrides it.
      source:
        type: string
        enum:
        - auto
        - figshare
        - mirror
        description: 'auto: figshare, then the mirror on network failure; figshare: never fall back; mirror:
          offline only.'
      timeout_s:
        type: number
        exclusiveMinimum: 0
        description: Network timeout of the figshare API and downloads (s).
    description: Where the Rodrigues et al. (2021) dataset comes from and how it is checked (rule download).
  paths:
    type: object
    additionalProperties: false
    required:
    - raw
    - processed
    - resources
    - results
    - logs
    properties:
      raw:
        type: string
        description: Downloaded dataset files (rule download).
      processed:
        type: string
        description: 'Prepared data: flights.parquet and flight_summary.csv (rule prepare_flights).'
      resources:
        type: string
        description: Intermediate files of the experiments (folds, fits, mission batches, Monte Carlo
          draws).
      results:
        type: string
        description: Final tables, figures and the report.
      logs:
        type: string
        description: Rule logs and Snakemake benchmark files.
    description: Folders of the data flow raw -> processed -> resources -> results, and of the logs.
  figures:
    type: object
    additionalProperties: false
    required:
    - dpi
    properties:
      dpi:
        type: integer
        minimum: 50
        description: PNG resolution (dots per inch).
    description: Figure settings of every rule that draws one (rules data_figures, wind_convention,
      exp1_figures, exp2_figures, exp3_figures, exp2_external); the one home of the dpi.
  data:
    type: object
    additionalProperties: false
    required:
    - example_flights
    - phases
    - anemometer
    - qc
    - floor
    properties:
      example_flights:
        type: array
        items:
          type: integer
          minimum: 1
        minItems: 1
        description: Flight ids drawn as example time series in results/data/figures/example_flights.
      phases:
        type: object
        additionalProperties: false
        required:
        - airborne_power_w
        - motors_on_power_w
        - min_airborne_s
        - cruise_speed_fraction
        - cruise_reference_s
        - altitude_tolerance_m
        - altitude_tolerance_fraction
        - min_leg_s
        properties:
          airborne_power_w:
            type: number
            exclusiveMinimum: 0
            description: 'Power above which the motors are at flight thrust: the airborne window (W).'
          motors_on_power_w:
            type: number
            exclusiveMinimum: 0
            description: 'Power above which the motors spin on the ground: phase ground (W).'
          min_airborne_s:
            type: number
            minimum: 0
            description: Shorter power bursts are not a flight (s).
          cruise_speed_fraction:
            type: number
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            description: 'Cruise: ground speed at least this fraction of the programmed speed (also the
              replays'' cruise detection).'
          cruise_reference_s:
            type: number
            exclusiveMinimum: 0
            description: Cruise height = median over this first/last part of cruise (s).
          altitude_tolerance_m:
            type: number
            exclusiveMinimum: 0
            description: Take-off ends / landing starts within this of the cruise height (m).
          altitude_tolerance_fraction:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            description: '... or within this fraction of it, whichever is smaller.'
          min_leg_s:
            type: number
            exclusiveMinimum: 0
            description: Straight cruise legs shorter than this are ignored (s).
        description: Thresholds of the flight-phase segmentation (sim.data.phases; method in sim/data/README.md).
      anemometer:
        type: object
        additionalProperties: false
        required:
        - frame
        - sense
        - offset_deg
        - offset_check_deg
        properties:
          frame:
            type: string
            enum:
            - world
            - body
            description: 'Frame of the logged wind angle: world or body.'
          sense:
            type: string
            enum:
            - cw
            - ccw
            description: 'Sense of the angle: cw (clockwise) or ccw.'
          offset_deg:
            type: number
            minimum: -360
            maximum: 360
            description: Rotation of the zero direction (deg).
          offset_check_deg:
            type: number
            minimum: 0
            description: Rule wind_convention fails if the best offset on the route flights differs by
              more than this (deg).
        description: Anemometer angle convention (single source; rule wind_convention checks it against
          the flights).
      qc:
        type: object
        additionalProperties: false
        required:
        - max_sample_gap_s
        - negative_current_tolerance_a
        - voltage_range_v
        - max_voltage_step_v
        - max_current_a
        - max_gps_step_m
        - mislogged_start_flights
        properties:
          max_sample_gap_s:
            type: number
            exclusiveMinimum: 0
            description: Flag sample_gap above this interval between samples (s).
          negative_current_tolerance_a:
            type: number
            minimum: 0
            description: Tolerated negative current (sensor offset with motors off, A).
          voltage_range_v:
            type: array
            items:
              type: number
            minItems: 2
            maxItems: 2
            description: Plausible pack voltage range [low, high] (V).
          max_voltage_step_v:
            type: number
            exclusiveMinimum: 0
            description: Largest plausible voltage step between samples (V).
          max_current_a:
            type: number
            exclusiveMinimum: 0
            description: Largest plausible current (A).
          max_gps_step_m:
            type: number
            exclusiveMinimum: 0
            description: Flag gps_jump above this position step between samples (m).
          mislogged_start_flights:
            type: array
            items:
              type: integer
              minimum: 1
            description: Flights whose start time in parameters.csv is known to be mis-logged.
        description: Quality-control thresholds (flights are flagged, never dropped; sim.data.qc).
      floor:
        type: object
        additionalProperties: false
        required:
        - group_by
        - secondary_group_by
        - exclude_flags
        properties:
          exclude_flags:
            type: array
            items:
              type: string
            uniqueItems: true
            description: QC flags of flights left out of the floor and of Experiment 1 (logs missing part
              of the mission).
          group_by:
            type: array
            minItems: 1
            items:
              type: string
              enum:
              - speed_ms
              - payload_g
              - altitude_m
              - route
            description: Columns that define the same mission (primary floor).
          secondary_group_by:
            type: array
            minItems: 1
            items:
              type: string
              enum:
              - speed_ms
              - payload_g
              - altitude_m
              - route
            description: Columns of the secondary (coarser) grouping.
        description: 'Empirical floor: leave-one-out MAPE of repeated missions (rule empirical_floor).'
    description: The real-data part (rules prepare_flights, wind_convention, empirical_floor, data_figures).
  exp1:
    type: object
    additionalProperties: false
    required:
    - platform
    - planner_platform
    - flights
    - folds
    - batches_per_fold
    - modes
    - seed
    - replay
    - fit
    - manufacturer
    - stats
    properties:
      envelope:
        type: object
        additionalProperties: false
        required: [upper_quantile]
        properties:
          upper_quantile:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            description: Quantile of the steady cruise legs (flights) that bounds airspeed, advance ratio and wind from above.
        description: The validated envelope of the calibration (rule exp1_envelope).
      manufacturer:
        type: object
        additionalProperties: false
        required: [reserve, avionics_w]
        properties:
          reserve:
            type: number
            minimum: 0
            maximum: 0.5
            description: State of charge left at landing for the reserve flight time.
          avionics_w:
            type: number
            minimum: 0
            description: Alternative avionics load (W) of the second prediction.
        description: DJI flight-time check of the learned efficiencies (sim.experiments.exp1.manufacturer).
      platform:
        type: string
        minLength: 1
        description: 'Platform file of the vehicle that flew the flights (its paper: block feeds the paper-model column).'
      planner_platform:
        type: string
        minLength: 1
        description: Stock platform the planner's calibration file is written for (same rotors as platform).
      flights:
        oneOf:
        - type: 'null'
        - type: array
          items:
            type: integer
            minimum: 1
          minItems: 1
          uniqueItems: true
        description: 'null: every eligible route flight; a list restricts to those ids.'
      folds:
        type: object
        additionalProperties: false
        required:
        - k
        - seed
        properties:
          k:
            type: integer
            minimum: 2
            description: Number of folds.
          seed:
            type: integer
            minimum: 0
            description: Seed of the fold assignment.
        description: Grouped K-fold (a group is one flight condition).
      batches_per_fold:
        type: integer
        minimum: 1
        description: Snakemake jobs per fold and mode for the closed-loop flights.
      modes:
        type: array
        items:
          enum: [replay, plan, plan_calm]
        minItems: 1
        uniqueItems: true
        description: 'Validation modes: replay (logged timing and wind), plan (route, programmed speed and altitude, payload, learned autopilot timing, mean wind), plan_calm (plan without wind).'
      seed:
        type: integer
        minimum: 0
        description: Base of the per-flight seeds (CRC32 of exp1:<seed>:<flight>).
      replay:
        type: object
        additionalProperties: false
        required:
        - tolerance_m
        - horizontal_accel_ms2
        - vertical_accel_ms2
        - idle_after_s
        - relative_humidity_pct
        - min_altitude_m
        - climate
        properties:
          tolerance_m:
            type: number
            exclusiveMinimum: 0
            description: Ramer-Douglas-Peucker tolerance of the cruise track (m).
          horizontal_accel_ms2:
            type: number
            exclusiveMinimum: 0
            description: Horizontal acceleration of the legs (m/s^2).
          vertical_accel_ms2:
            type: number
            exclusiveMinimum: 0
            description: Vertical acceleration of climb and descent (m/s^2).
          idle_after_s:
            type: number
            minimum: 0
            description: Motors-off tail of the simulated log (s; not counted).
          relative_humidity_pct:
            type: number
            minimum: 0
            maximum: 100
            description: Relative humidity (%; not logged).
          min_altitude_m:
            type: number
            exclusiveMinimum: 0
            description: Lowest waypoint height (m).
          climate:
            type: object
            additionalProperties: false
            required: [model, constant_c]
            properties:
              model:
                enum: [constant, diurnal]
                description: 'constant: constant_c for every flight; diurnal: the month''s mean daily minimum and maximum joined by half cosines over the day.'
              constant_c:
                type: number
                minimum: -60
                maximum: 60
                description: Temperature of the constant model, and of months without normals (C).
              monthly_max_c:
                type: object
                additionalProperties: {type: number, minimum: -60, maximum: 60}
                description: Mean daily maximum temperature per month (C).
              monthly_min_c:
                type: object
                additionalProperties: {type: number, minimum: -60, maximum: 60}
                description: Mean daily minimum temperature per month (C).
              min_hour:
                type: number
                minimum: 0
                maximum: 24
                description: Local hour of the daily minimum.
              max_hour:
                type: number
                minimum: 0
                maximum: 24
                description: Local hour of the daily maximum.
            description: Temperature model of the flights (sim.experiments.exp1.climate; not logged).
        description: How a logged flight becomes a replay or plan mission (sim.experiments.exp1.replay).
      fit:
        type: object
        additionalProperties: false
        required: [grid_s, physics, variants, figure_of_merit, bounds, x0, priors, tilt_scale, steady]
        properties:
          grid_s:
            type: number
            exclusiveMinimum: 0
            description: Measured states resampled every grid_s seconds.
          physics:
            enum: [wake, advance_ratio, none]
            description: Primary physics variant (sim.experiments.exp1.calibration.PHYSICS_VARIANTS).
          variants:
            type: array
            items: {enum: [wake, advance_ratio, none]}
            minItems: 1
            uniqueItems: true
            description: Physics variants fitted for the model-form spread.
          figure_of_merit:
            type: array
            items:
              type: number
            minItems: 2
            maxItems: 2
            description: Hover figure-of-merit range [low, high]; bounds the rotor factor.
          bounds:
            type: object
            additionalProperties: false
            required: [rotor_drag_coefficient, drag_area_m2, package_drag_area_m2, avionics_power_w, wake_interference, induced_mu_slope]
            properties:
              rotor_drag_coefficient:
                type: array
                items:
                  type: number
                minItems: 2
                maxItems: 2
                description: Bounds of c in the rotor drag H = c T mu.
              drag_area_m2:
                type: array
                items:
                  type: number
                minItems: 2
                maxItems: 2
                description: Bounds of the body drag area C_d A (m^2).
              package_drag_area_m2:
                type: array
                items:
                  type: number
                minItems: 2
                maxItems: 2
                description: Bounds of the parcel's drag area (m^2).
              avionics_power_w:
                type: array
                items:
                  type: number
                minItems: 2
                maxItems: 2
                description: Bounds of the constant electrical load (W).
              wake_interference:
                type: array
                items:
                  type: number
                minItems: 2
                maxItems: 2
                description: Bounds of the wake-interference strength (variant wake).
              induced_mu_slope:
                type: array
                items:
                  type: number
                minItems: 2
                maxItems: 2
                description: Bounds of the advance-ratio slope of kappa (variant advance_ratio).
            description: Bounds [low, high] of the fitted parameters.
          x0:
            type: object
            additionalProperties: {type: number}
            description: Start values of the fitted parameters (by name; the rotor factor starts mid-range).
          priors:
            type: object
            additionalProperties:
              type: array
              items: {type: number}
              minItems: 2
              maxItems: 2
            description: Gaussian priors [mean, sd] by parameter name.
          tilt_scale:
            type: number
            exclusiveMinimum: 0
            description: Unit of the tilt residuals (tangent of the tilt).
          steady:
            type: object
            additionalProperties: false
            required: [accel_ms2, vz_ms]
            properties:
              accel_ms2:
                type: number
                exclusiveMinimum: 0
                description: Steady cruise samples have a horizontal acceleration below this (m/s^2).
              vz_ms:
                type: number
                exclusiveMinimum: 0
                description: Steady cruise samples have a climb rate below this in magnitude (m/s).
            description: Which cruise samples are steady (their tilt is compared).
        description: Calibration fit on the training folds (sim.experiments.exp1.calibration).
      peers:
        type: object
        additionalProperties: false
        properties:
          platform:
            oneOf:
            - type: 'null'
            - type: string
              minLength: 1
            description: Platform file (sim/vehicle/platforms/<name>.yaml) of the peer models'
              vehicle constants; null = exp1.platform.
        description: Peer models of the comparison (sim/models/peers); optional, default
          {platform = exp1.platform}.
      stats:
        type: object
        additionalProperties: false
        required:
        - tost_margin_pct
        - n_boot
        - seed
        properties:
          tost_margin_pct:
            type: number
            exclusiveMinimum: 0
            description: Equivalence margin of the TOST, % of the mean real energy.
          n_boot:
            type: integer
            minimum: 100
            description: Bootstrap resamples of the MAPE interval.
          seed:
            type: integer
            minimum: 0
            description: Bootstrap seed.
        description: Statistics of Table 2.
    description: 'Experiment 1: held-out validation on the M100 route flights (sim/experiments/exp1/README.md).'
  exp2:
    type: object
    additionalProperties: false
    required:
    - batch_size
    - mission
    - environment
    - cases
    - speeds
    - capacity_factor
    - parameter_sets
    - transfer
    - speeds_beyond
    - turbulence
    - parameter_mc
    - calibration_band
    - extended
    properties:
      parameter_sets:
        type: array
        items: {enum: [paper, realistic]}
        minItems: 1
        uniqueItems: true
        description: Parameter sets flown by Experiments 2 and 3 (paper = the platform files; realistic = the M100-learned efficiencies transferred, rule transfer_platforms).
      transfer:
        type: object
        additionalProperties: false
        required: [reynolds_exponent, drag_area]
        properties:
          reynolds_exponent:
            type: number
            minimum: 0
            maximum: 1
            description: n in Cd0 ~ Re^-n for the blade profile drag of other rotors.
          drag_area:
            type: object
            additionalProperties: false
            required: [anchor, exponent, measured]
            description: Airframe drag area of the realistic set, C_d A = A0 (m / m0)^exponent from an anchor.
            properties:
              anchor:
                enum: [measured, m100]
                description: measured = the wind-tunnel airframe below; m100 = the M100's fitted C_d A at its mass.
              exponent:
                type: number
                minimum: 0
                maximum: 1
                description: Mass exponent of the drag area (2/3 = geometric similarity).
              measured:
                type: object
                additionalProperties: false
                required: [cda_m2, mass_kg, source]
                description: The measured anchor (drag area, the vehicle's mass, its source).
                properties:
                  cda_m2: {type: number, exclusiveMinimum: 0, description: Measured airframe C_d A (m^2).}
                  mass_kg: {type: number, exclusiveMinimum: 0, description: Mass of the measured vehicle (kg).}
                  source: {type: string, minLength: 1, description: Where the measurement comes from.}
        description: How the M100 calibration transfers to other platforms (sim.experiments.exp23.transfer).
      speeds_beyond:
        type: object
        additionalProperties: false
        required: [step_ms, fraction_of_max, max_ms, extend_step_ms, extend_fraction_of_max]
        properties:
          step_ms:
            type: number
            exclusiveMinimum: 0
            description: Step of the closed-loop speeds above the grid (m/s).
          fraction_of_max:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            description: Highest airspeed flown as a fraction of the maximum level airspeed.
          extend_step_ms:
            type: number
            exclusiveMinimum: 0
            description: Step of the further speeds flown while a curve's lowest energy is still its fastest point (m/s).
          extend_fraction_of_max:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            description: Highest airspeed of those further speeds, as a fraction of the maximum level airspeed; an optimum still at the fastest flown speed there is reported "at the flown limit".
          max_ms:
            type: number
            exclusiveMinimum: 0
            description: Highest speed flown in any case (m/s).
        description: Closed-loop speeds above the grid so that the optima are bracketed by flown speeds (rules exp2_beyond and exp3_beyond).
      batch_size:
        type: integer
        minimum: 1
        description: Missions per Snakemake job.
      mission:
        $ref: '#/$defs/exp_mission'
        description: The straight mission of Experiments 2 and 3.
      environment:
        type: object
        additionalProperties: false
        required:
        - temperature_c
        - relative_humidity_pct
        properties:
          temperature_c:
            type: number
            minimum: -60
            maximum: 60
            description: Temperature (C).
          relative_humidity_pct:
            type: number
            minimum: 0
            maximum: 100
            description: Relative humidity (%).
        description: Ambient conditions of Experiment 2.
      cases:
        $ref: '#/$defs/exp_cases'
        description: Platforms and payloads.
      speeds:
        $ref: '#/$defs/exp_speeds'
        description: Cruise-speed grid.
      capacity_factor:
        type: number
        minimum: 1
        description: Pack capacity multiplier of every flight of Experiments 2 and 3 (feasibility is replayed
          on the real pack).
      steady_cruise:
        type:
        - object
        - 'null'
        additionalProperties: false
        required:
        - settle_s
        - window_s
        properties:
          settle_s:
            type: number
            minimum: 0
            description: Cruise flown before the window, for the acceleration's transient to decay (s).
          window_s:
            type: number
            exclusiveMinimum: 0
            description: Cruise over which the steady power is measured and extended over the rest (s).
        description: 'The steady-cruise window of Experiments 2-3 (sim/experiments/exp23/shortcut.py): a
          point without turbulence flies its cruise cut to settle_s + window_s and the rest is extended
          at the window''s power; null (or exact: true) flies every cruise in full.' 
      turbulence:
        type: object
        additionalProperties: false
        required:
        - sigma_ms
        - draws
        - speeds
        properties:
          sigma_ms:
            type: number
            minimum: 0
            description: Horizontal turbulence intensity (m/s).
          draws:
            type: integer
            minimum: 0
            description: Turbulent curves per case.
          speeds:
            $ref: '#/$defs/exp_speeds'
            description: Speed grid of the turbulent curves.
        description: Closed-loop Dryden turbulence Monte Carlo.
      parameter_mc:
        type: object
        additionalProperties: false
        required:
        - draws
        - seed
        - relative_sigma
        properties:
          draws:
            type: integer
            minimum: 0
            description: Draws per case.
          seed:
            type: integer
            minimum: 0
            description: Seed (mixed with each curve's key).
          relative_sigma:
            type: object
            additionalProperties: false
            required:
            - sim
            - paper
            properties:
              sim:
                $ref: '#/$defs/exp_sigmas'
                description: Per dotted PlatformSpec field, for the simulator.
              paper:
                $ref: '#/$defs/exp_sigmas'
                description: Per PaperParams field, for the paper's equations.
            description: Relative 1-sigma of the perturbed parameters.
        description: Platform-parameter Monte Carlo through the quasi-steady energy (rule exp2_parameter_mc).
      calibration_band:
        type: object
        additionalProperties: false
        required:
        - draws
        - seed
        - speed_step_ms
        properties:
          draws:
            type: integer
            minimum: 1
            description: Draws of the calibration (one draw = one calibration, shared by every platform and case).
          seed:
            type: integer
            minimum: 0
            description: Seed of the draws (mixed with the physics variant's name).
          speed_step_ms:
            type: number
            exclusiveMinimum: 0
            description: Step of the dense speed range on which each draw's optimum is found (m/s), from the grid's lowest speed to the draw's maximum level airspeed (at most extended.max_speed_ms).
        description: The realistic set's band from the calibration's own uncertainty (fitted covariance + fold spread) propagated through the transfer and the quasi-steady mission energy (rules exp2_calibration_band, exp3_calibration_band; sim/experiments/exp23/calibration_band.py).
      extended:
        type: object
        additionalProperties: false
        required:
        - max_speed_ms
        - step_ms
        properties:
          max_speed_ms:
            type: number
            exclusiveMinimum: 0
            description: Upper bound of the search (m/s).
          step_ms:
            type: number
            exclusiveMinimum: 0
            description: Coarse search grid step (m/s).
        description: Optimum beyond the speed grid (rule exp2_extended).
    description: 'Experiment 2: energy-optimal cruise speed (Table 4, Figure 2).'
  exp3:
    type: object
    additionalProperties: false
    required:
    - batch_size
    - cases
    - speeds
    - baseline
    - scenarios
    - wind_scan
    properties:
      batch_size:
        type: integer
        minimum: 1
        description: Missions per Snakemake job.
      cases:
        $ref: '#/$defs/exp_cases'
        description: Platforms and payloads.
      speeds:
        $ref: '#/$defs/exp_speeds'
        description: Cruise-speed grid of the named scenarios.
      baseline:
        type: string
        minLength: 1
        description: Name of the baseline scenario.
      scenarios:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required:
          - name
          - temperature_c
          - relative_humidity_pct
          - wind_ms
          - wind_direction
          properties:
            name:
              type: string
              pattern: ^[A-Za-z0-9_]+$
              description: Scenario name (letters, digits, _).
            temperature_c:
              type: number
              minimum: -60
              maximum: 60
              description: Temperature (C).
            relative_humidity_pct:
              type: number
              minimum: 0
              maximum: 100
              description: Relative humidity (%).
            wind_ms:
              type: number
              minimum: 0
              description: Wind speed (m/s).
            wind_direction:
              type: string
              enum:
              - calm
              - head
              - tail
              - cross
              description: calm, head, tail or cross (mission frame).
          description: One scenario.
        description: Named scenarios (wind in the mission frame).
      wind_scan:
        type: object
        additionalProperties: false
        required:
        - min_ms
        - max_ms
        - step_ms
        - speeds
        properties:
          min_ms:
            type: number
            description: Lowest along-track wind (m/s; negative = headwind).
          max_ms:
            type: number
            description: Highest along-track wind (m/s).
          step_ms:
            type: number
            exclusiveMinimum: 0
            description: Scan step (m/s).
          speeds:
            $ref: '#/$defs/exp_speeds'
            description: Speed grid of the scan curves.
        description: Along-track wind scan for the optimal speed vs wind.
    description: 'Experiment 3: environmental penalties (Table 3, Figure 3); mission and pack scaling
      are exp2''s.'
  report:
    type: object
    additionalProperties: false
    required:
    - title
    - short_title
    - author
    - abstract_intro
    - margin_mm
    - min_png_dpi
    - targets
    properties:
      title:
        type: string
        minLength: 1
        description: Title.
      short_title:
        type: string
        minLength: 1
        description: Running header.
      author:
        type: string
        minLength: 1
        description: Author line.
      abstract_intro:
        type: string
        minLength: 1
        description: Scope statement opening the abstract (text only; numbers come from the results).
      margin_mm:
        type: number
        minimum: 5
        maximum: 50
        description: A4 page margin (mm).
      min_png_dpi:
        type: number
        exclusiveMinimum: 0
        description: Minimum PNG resolution at printed width.
      targets:
        type: object
        additionalProperties: false
        required:
        - replay_below_regression_pct
        - planning_floor_factor
        - power_shape_pct
        - manufacturer_pct
        - strong_correlation
        properties:
          replay_below_regression_pct:
            type: number
            minimum: 0
            exclusiveMaximum: 100
            description: Target of Experiment 1's replay mode, percent below the MAPE of the duration x payload regression on the same flights (issue 16).
          planning_floor_factor:
            type: number
            exclusiveMinimum: 0
            description: Target of Experiment 1's planning mode, MAPE at most this factor times the condition-mean (leave-one-out) floor per payload (issue 16).
          power_shape_pct:
            type: number
            exclusiveMinimum: 0
            description: Target of the power shape, every cruise and hover bin's median model power within +-this percent of the measured (issue 9).
          manufacturer_pct:
            type: number
            exclusiveMinimum: 0
            description: Target of the manufacturer check, DJI's published M100 flight times predicted within +-this percent in every case.
          strong_correlation:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            description: Absolute correlation of two fitted parameters above which the fit table lists the pair.
        description: Targets the report checks the results against (each stated as met or not, with the numbers).
    description: The report (rule report).
  external:
    type: object
    additionalProperties: false
    required:
    - platform
    - masses_kg
    - hover_match
    - above_ms
    - fit_step_ms
    - environment
    - wind_nuisance_ms
    - battery_soc
    - per_metre
    - term_speeds_ms
    - curves
    properties:
      platform:
        type: string
        minLength: 1
        description: Platform whose parameter sets are compared (its realistic files come from rule transfer_platforms, so it must be a platform of Experiments 2-3).
      masses_kg:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        uniqueItems: true
        description: Take-off masses (kg) of the mass bracket; the platform file's mass and the hover-matched mass are added.
      hover_match:
        type: string
        minLength: 1
        description: Key of the power source (workflow/resources/external/sources.yaml) whose hover power sets the hover-matched mass.
      above_ms:
        type: number
        exclusiveMinimum: 0
        description: The summary's high-speed metrics use the data above this speed (m/s), the M100 calibration's top steady-cruise airspeed.
      fit_step_ms:
        type: number
        exclusiveMinimum: 0
        description: Speed step (m/s) at which a polynomial source is compared on its domain.
      environment:
        type: object
        additionalProperties: false
        required: [temperature_c, relative_humidity_pct, altitude_m]
        properties:
          temperature_c:
            type: number
            minimum: -60
            maximum: 60
            description: Air temperature at the site (C).
          relative_humidity_pct:
            type: number
            minimum: 0
            maximum: 100
            description: Relative humidity (percent).
          altitude_m:
            type: number
            minimum: 0
            description: Flight height above the site (m).
        description: Air of the comparison (the external tests do not state theirs).
      wind_nuisance_ms:
        type: number
        minimum: 0
        description: Along-track wind (m/s) of the wind nuisance, the model's ratio as out-and-back legs at the data's speeds as ground speeds; 0 = off.
      battery_soc:
        type: number
        minimum: 0
        maximum: 1
        description: State of charge at which the model's battery turns power into current (for a current source).
      per_metre:
        type: object
        additionalProperties: false
        required: [min_ms, max_ms, step_ms, within_pct]
        properties:
          min_ms:
            type: number
            exclusiveMinimum: 0
            description: Lowest speed of the energy-per-metre search (m/s).
          max_ms:
            type: number
            exclusiveMinimum: 0
            description: Search bound of the model (m/s), capped at its level-flight limit.
          step_ms:
            type: number
            exclusiveMinimum: 0
            description: Grid step before the Brent refinement (m/s).
          within_pct:
            type: number
            exclusiveMinimum: 0
            description: The flat range reported, speeds within this percent of the minimum.
        description: Speed of least energy (charge) per metre of steady cruise, model and data.
      term_speeds_ms:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        description: Speeds (m/s) of the model's power-term split and sensitivities (external_terms.csv).
      curves:
        type: object
        additionalProperties: false
        required: [max_ms, step_ms]
        properties:
          max_ms:
            type: number
            exclusiveMinimum: 0
            description: Highest speed of the model curves (m/s).
          step_ms:
            type: number
            exclusiveMinimum: 0
            description: Speed step of the model curves (m/s).
        description: The model's curves from hover (external_curves.csv, the figure).
    description: 'Held-out check beyond the calibration envelope against published power-vs-speed data (rule exp2_external, issue 20 sec. 3): nothing is fitted to the data.'
$defs:
  exp_mission:
    type: object
    additionalProperties: false
    required:
    - distance_m
    - altitude_m
    - heading_deg
    properties:
      distance_m:
        type: number
        exclusiveMinimum: 0
        description: Cruise distance (m).
      altitude_m:
        type: number
        exclusiveMinimum: 0
        description: Cruise height (m).
      heading_deg:
        type: number
        minimum: -360
        maximum: 360
        description: Compass heading (deg clockwise from north).
      power_dt_s:
        type:
        - number
        - 'null'
        exclusiveMinimum: 0
        description: Power-chain period (s), a multiple of the 20 ms control period dividing the 0.1 s
          log; null = every control step.
    description: 'Straight mission: take off, climb, fly distance_m on heading_deg, land.'
  exp_cases:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required:
      - platform
      - payloads_kg
      properties:
        platform:
          type: string
          minLength: 1
          description: Platform name (sim/vehicle/platforms/<name>.yaml).
        payloads_kg:
          type: array
          minItems: 1
          items:
            type: number
            minimum: 0
          description: Payloads (kg).
        parameter_sets:
          type: array
          minItems: 1
          uniqueItems: true
          items: {enum: [paper, realistic]}
          description: The parameter sets this case flies (a subset of the section's; default all of them). The instrumented M100 flies the realistic set only (its calibration); the paper set is Choi's parameters of the paper's platforms.
    description: List of {platform, payloads_kg[, parameter_sets]}.
  exp_speeds:
    oneOf:
    - type: object
      additionalProperties: false
      required:
      - min_ms
      - max_ms
      - step_ms
      properties:
        min_ms:
          type: number
          exclusiveMinimum: 0
          description: Lowest speed (m/s).
        max_ms:
          type: number
          exclusiveMinimum: 0
          description: Highest speed (m/s).
        step_ms:
          type: number
          exclusiveMinimum: 0
          description: Step (m/s).
    - type: array
      minItems: 1
      items:
        type: number
        exclusiveMinimum: 0
    description: A range {min_ms, max_ms, step_ms} or an explicit list of speeds (m/s).
  exp_sigmas:
    type: object
    additionalProperties:
      type: number
      minimum: 0
      maximum: 0.5
    description: Relative 1-sigma per parameter name.
description: Pipeline configuration (config/config.yaml; overlays such as config/smoke.yaml are merged
  over it).
