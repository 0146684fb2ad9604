# Reduced configuration for CI and quick checks, merged over config/config.yaml:
#   snakemake --cores 2 --configfile config/smoke.yaml
# The data part always uses all 209 flights (it takes about a minute); experiments are reduced.
data:
  example_flights: [1]
# Experiments 2-3: one platform/payload, 5 speeds, 1 km, tiny Monte Carlo (CI).
exp2:
  batch_size: 4
  mission: {distance_m: 1000.0, altitude_m: 20.0, heading_deg: 0.0, power_dt_s: 0.1}
  cases: [{platform: iris, payloads_kg: [0.5]}]
  speeds: [4.0, 7.0, 10.0, 13.0, 16.0]
  turbulence: {sigma_ms: 0.75, draws: 1, speeds: [4.0, 8.0, 12.0, 16.0]}
  parameter_mc:
    draws: 20
  calibration_band: {draws: 20, seed: 20260520, speed_step_ms: 0.5}
exp3:
  batch_size: 4
  cases: [{platform: iris, payloads_kg: [0.5]}]
  speeds: [4.0, 7.0, 10.0, 13.0, 16.0]
  scenarios:
    - {name: baseline, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 0.0, wind_direction: calm}
    - {name: head_5, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 5.0, wind_direction: head}
    - {name: tail_5, temperature_c: 25.0, relative_humidity_pct: 50.0, wind_ms: 5.0, wind_direction: tail}
    - {name: cold_dry_head_5, temperature_c: 0.0, relative_humidity_pct: 50.0, wind_ms: 5.0, wind_direction: head}
  wind_scan: {min_ms: -5.0, max_ms: 5.0, step_ms: 5.0, speeds: [4.0, 7.0, 10.0, 13.0, 16.0]}
exp1:
  # Twelve route flights in four conditions (speeds 4-12 m/s, payloads 0-500 g, 25-100 m),
  # two folds, one batch per fold.
  flights: [1, 5, 6, 107, 155, 232, 59, 157, 185, 97, 109, 239]
  folds: {k: 2, seed: 2026}
  batches_per_fold: 1
  stats: {tost_margin_pct: 5.0, n_boot: 200, seed: 0}
