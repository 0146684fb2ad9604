# Verbatim quotations of Choi (2026) used in the report's Discussion and elsewhere, with where
# they stand in the preprint (doi:10.20944/preprints202604.0751.v1; section numbers of v1).
# Each quote must appear character for character in the preprint's text
# (tests/test_report_sections.py checks them against /work/shared/paper/ when it is present);
# "values" are the numbers a quote states, for comparison with ours (never typed into templates).
validation:
  quote: "validated against real-world telemetry with MAPE below 11%"
  where: "Highlights"
  values: {mape_pct: 11.0}
statistics:
  quote: "the two datasets are not statistically distinguishable"
  where: "sec. 3.1.2"
optimal_speed:
  quote: "Optimal cruise speeds of 8–10 m/s were identified for three multirotor UAV platforms"
  where: "Highlights; also the Abstract and sec. 4"
  values: {v_lo_ms: 8.0, v_hi_ms: 10.0}
headwind:
  quote: "Headwinds alone increased energy consumption by up to 25%"
  where: "Abstract"
  values: {change_max_pct: 25.0}
cold_dry:
  quote: "combined cold-dry and headwind conditions resulted in increases of up to 53% for lightweight platforms"
  where: "Abstract"
  values: {change_max_pct: 53.0}
density_hot:
  quote: "ρ decreased by approximately 6.3% relative to the standard reference"
  where: "sec. 2.3"
density_cold:
  quote: "increased ρ by 9.7%"
  where: "sec. 2.3"
# The Octocopter with 5 kg over the same 5 km mission, quoted three ways.
octocopter_5kg:
  - quote: "the baseline energy output of approximately 180 Wh at 8 m/s with a 5-kg payload"
    where: "sec. 3.1.3"
    values: {energy_wh: 180.0, speed_ms: 8.0}
  - quote: "the calibrated energy use of the Octocopter was 180 Wh at 8 m/s with a 5-kg payload"
    where: "sec. 3.2"
    values: {energy_wh: 180.0, speed_ms: 8.0}
  - quote: "For the Octocopter, baseline consumption was approximately 240 Wh at 10 m/s"
    where: "sec. 3.3; the paper's Table 3 gives 240 Wh as the baseline at the 5 kg payload of sec. 2.3"
    values: {energy_wh: 240.0, speed_ms: 10.0}
  - quote: "the energy use of the Octocopter at 5 kg reached 350 Wh"
    where: "sec. 3.2"
    values: {energy_wh: 350.0}
  - quote: "a 5-kg payload on the Octocopter reached approximately 350 Wh per 5-km mission"
    where: "sec. 4, Conclusions"
    values: {energy_wh: 350.0}
