# The report's names of the pipeline's keys: one home for every vocabulary (platforms, parameter
# sets, models, scenarios, physics variants, validation modes, baselines, peers, evidence classes,
# footnote marks). Templates use label("platform", "iris"); context builders ctx.labels.name(...).
# Each entry: name (in tables and sentences) and, where a term needs it, a definition (glossary).

platform:
  iris: {name: Iris}
  typhoon_h480: {name: Typhoon H480}
  octocopter: {name: Octocopter}
  m100: {name: Matrice 100 (stock)}
  m100_rodrigues: {name: Matrice 100 (instrumented)}
  m100_tb47d: {name: Matrice 100, TB47D pack}
  m100_dual_tb48d: {name: Matrice 100, two TB48D packs}

parameter_set:
  paper:
    name: paper-geometry set
    short: paper geometry
    definition: >-
      The paper's masses, drag coefficients, frontal and disc areas of each platform, flown with
      our rotor, motor, ESC and battery models (not the paper's vehicle model: its efficiencies
      are not used).
  realistic:
    name: M100-calibrated set
    short: M100-calibrated
    definition: >-
      The rotor efficiency, rotor drag and speed-shape parameter fitted on the real M100 flights,
      transferred to each platform by the scaling rules of the Methods; body drag area by
      geometric similarity from a measured airframe.

model:
  sim: {name: simulator}
  paper: {name: "Eqs. (3)–(9)"}

mode:
  replay:
    name: replay
    definition: the logged timing (phase durations) and the flight's mean measured wind
  plan:
    name: planning
    definition: >-
      what a planner knows before take-off: route, programmed speed and altitude, payload, the
      autopilot's timing learned on the training folds, and the flight's mean wind
  plan_calm:
    name: planning, calm air
    definition: the planning mode without wind

variant:
  advance_ratio:
    name: advance-ratio κ(μ)
    definition: induced-power factor growing with the advance ratio, κ = κ₀(1 + s μ)
  wake:
    name: rear-rotor wake
    definition: the front rotors' wake raises the rear rotors' induced velocity in forward flight
  none:
    name: no shape term
    definition: neither term (κ constant, isolated rotors)
  advance_ratio_altdrag:
    name: advance-ratio κ(μ), M100-anchored drag
    definition: the primary variant with the body drag area scaled from the M100's fitted value

scenario:
  baseline: {name: calm, short: calm}
  head_5: {name: 5 m/s headwind, short: head 5}
  tail_5: {name: 5 m/s tailwind, short: tail 5}
  cross_5: {name: 5 m/s crosswind, short: cross 5}
  head_10: {name: 10 m/s headwind, short: head 10}
  tail_10: {name: 10 m/s tailwind, short: tail 10}
  cross_10: {name: 10 m/s crosswind, short: cross 10}
  cold_dry_head_5: {name: "cold (0 °C) with a 5 m/s headwind", short: "0 °C, head 5"}
  hot_humid_head_5: {name: "hot-humid (40 °C, 80 %) with a 5 m/s headwind", short: "40 °C, head 5"}

baseline:
  this_work: {name: this work}
  duration_payload: {name: duration × payload regression}
  mission_regression: {name: mission regression}
  floor_loo: {name: condition-mean floor (leave-one-out)}
  floor_true: {name: condition-mean floor (true-mean estimate)}
  paper_table2: {name: "the paper's Table 2 (its flights, its simulator)"}

peer:
  liu2017: {name: Liu et al. 2017}
  stolaroff2018: {name: Stolaroff et al. 2018}
  dorling2017: {name: Dorling et al. 2017}
  dandrea2014: {name: D'Andrea 2014}
  kirschstein2020: {name: Kirschstein 2020}

evidence:
  arithmetic:
    name: arithmetic
    definition: the paper's Eqs. (3)–(9) evaluated exactly as written; no claim about a vehicle
  inside:
    name: inside
    definition: our model inside the validated envelope of the vehicle it was tested on
  extrapolated:
    name: extrapolated
    definition: >-
      our model outside that envelope (another vehicle, faster, or other loadings); the number
      depends on the transfer rules and on physics not tested against data
  n/a: {name: "–"}
  data: {name: data}

parameter:
  rotor_factor: {name: rotor factor (κ and C_d0 multiplier)}
  rotor_drag_coefficient: {name: rotor drag coefficient}
  drag_area_m2: {name: body drag area}
  package_drag_area_m2: {name: parcel drag area}
  avionics_power_w: {name: avionics load}
  interference: {name: "speed-shape parameter (slope of κ(μ))"}

quantity:
  airspeed_ms: {name: airspeed, unit: m/s}
  advance_ratio: {name: advance ratio μ, unit: "–"}
  disc_loading_n_m2: {name: disc loading, unit: N/m²}
  hover_thrust_share: {name: hover thrust share, unit: "–"}
  payload_fraction: {name: payload fraction, unit: "–"}
  wind_ms: {name: mean wind, unit: m/s}

claim:
  energy: {name: "Minimum mission energy (the paper's Table 4)"}
  density: {name: "Air-density changes (the paper's sec. 2.3)"}

# One mark per cause, used in tables (footnote("key") prints the mark; notes explain it).
footnote:
  infeasible_pack: {mark: "†", text: the real pack cannot complete the mission (flown with a larger pack to finish the curve)}
  failed_run: {mark: "‡", text: the closed-loop run failed (diverged or left its track); no energy}
  not_bracketed: {mark: "§", text: "optimum not bracketed by flown speeds: at the flown limit"}
  extrapolated: {mark: "*", text: extrapolated beyond the validated envelope}

# Symbols and terms of the glossary (in order).
symbol:
  mu: {name: μ, definition: "advance ratio: in-plane airspeed of a rotor over its blade-tip speed, V_ip/(ΩR)"}
  kappa: {name: "κ, κ₀", definition: "induced-power factor (κ₀ in hover); κ(μ) = κ₀(1 + s μ)"}
  s: {name: s, definition: "speed-shape parameter: slope of κ with μ"}
  fr: {name: f_r, definition: "rotor factor: the calibration's multiplier of κ₀ and C_d0"}
  fm: {name: FM, definition: "hover figure of merit: ideal (momentum-theory) over actual rotor power"}
  c: {name: c, definition: "rotor-drag coefficient: in-plane rotor drag H = c T μ"}
  cda: {name: C_D A, definition: "body drag area: drag force over dynamic pressure"}
  cd0: {name: C_d0, definition: "blade profile-drag coefficient"}
  sigma: {name: σ, definition: "rotor solidity (blade area over disc area)"}
  vh: {name: v_h, definition: "hover induced velocity, (T/2ρA)^(1/2)"}
  pav: {name: P_av, definition: "constant avionics load at the battery"}
  dl: {name: disc loading, definition: "weight over the total rotor disc area"}
  envelope: {name: validated envelope, definition: "the ranges of airspeed, μ, disc loading, thrust share, payload fraction and wind covered by the calibration flights"}
  floor: {name: condition-mean floor, definition: "each flight predicted by the mean energy of the other flights of its condition: the best any model of the programmed conditions can do"}
  true_mean: {name: true-mean estimate, definition: "the floor with the noise of the mean of the other flights removed"}
  bracketed: {name: bracketed optimum, definition: "an optimum with completed flown speeds on both sides; otherwise at the flown limit"}

# The published measurements of the external held-out check (workflow/resources/external).
external:
  difranco2016_authorfit: {name: "Di Franco & Buttazzo 2016, authors' fit"}
  difranco2016_digitised: {name: "Di Franco & Buttazzo 2016, digitised points"}
  chang2016_digitised: {name: "Chang et al. 2016, current (digitised)"}
