# Published multirotor power (or current) versus flight speed beyond the M100 calibration's
# ~11 m/s, for the held-out check of rule exp2_external (sim.experiments.exp23.external).
# Points are in power_vs_speed.csv (one row per point, each naming its source below); the
# authors' own fit of Di Franco & Buttazzo is a polynomial, so its coefficients live here.
# Every number was re-read from the artefact named (repository, commit, path) when it was
# committed; README.md in this folder says how, and carries the licence notices.
# NOTHING here is fitted to, or used by, any model: the comparison is held out.
sources:
  difranco2016_authorfit:
    kind: polynomial
    quantity: power
    unit: W
    citation: >-
      C. Di Franco and G. Buttazzo, "Coverage Path Planning for UAVs Photogrammetry with Energy
      and Resolution Constraints", J. Intell. Robot. Syst. 83(3-4):445-462 (2016),
      doi:10.1007/s10846-016-0348-x
    vehicle: "3DR IRIS quadrotor (the repository's title: 'An accurate Energy model for a IRIS 3DR quadrotor'); mass, payload, propellers and pack not stated in the artefact"
    test: "outdoor free flight at constant speed on straight legs (autopilot-trimmed), the authors' model of their measurements"
    speed_type: "not stated (airspeed or GPS ground speed unknown); the wind during the tests is unknown"
    repository: github.com/carmelodfr/iris3DR_energy_model
    commit: 4c63a9dc1525765654a32c1e9c3bd3620bfbc384
    path: energy_model/E_model.mat
    file_sha256: cb045a60c2253b9365eef8e9f759e30d5a8ab25cdb95f5986ffcd0db9b3fe1b4
    licence: MIT
    copyright: "Copyright (c) 2019 carmelodfr"
    how_obtained: >-
      field E_model.v_coefficents of the MATLAB file, read with scipy.io.loadmat; the authors'
      predict_energy_straight_path.m uses it as the power at constant speed
      (P_speed = poly2sym(E_model.v_coefficents); E = P(v) d / v). MATLAB order: highest power
      first, v in m/s, P in W. The file is unchanged since the repository's first commit
      86eff3e3377b6d7899a966a765100507ebd4e9d6 (blob b634c6b7fd017efeb6ec72d9be32459e8db93dcd).
    uncertainty: >-
      a least-squares fit, not a measurement: the measured speed range is not stated (the
      authors' deceleration model starts from 15 m/s, their example sets max_speed = 14);
      evaluated only on [0, 15] m/s. The digitised points below scatter about it by -8 % to
      +2.4 % (about +-5 % above 13 m/s), which is the measurement noise to read it against.
    coefficients: [0.003683806457168736, 0.02254081880192812, -0.6962411567465551, 0.32981881218628495, 221.2786072982807]
    domain_ms: [0.0, 15.0]
  difranco2016_digitised:
    kind: points
    quantity: power
    unit: W
    citation: >-
      C. Di Franco and G. Buttazzo, "Coverage Path Planning for UAVs Photogrammetry with Energy
      and Resolution Constraints", J. Intell. Robot. Syst. 83(3-4):445-462 (2016),
      doi:10.1007/s10846-016-0348-x (the power-vs-speed figure; figure number not read)
    vehicle: "3DR IRIS quadrotor (as above); mass not stated"
    test: "outdoor free flight at constant speed on straight legs (as above); measured power, presumably at the battery (not confirmed)"
    speed_type: "as plotted: airspeed or ground speed not stated; wind unknown"
    repository: github.com/rymanderson/drone_awe
    commit: 396ed030f277a96365c7cbfaffb3d2006e5b12a8
    path: drone_awe/params/Validation/DiFranco2016/data.txt
    licence: MIT
    copyright: "Copyright 2019 Ryan Anderson and Tyler Critchfield"
    how_obtained: >-
      third-party digitisation of the paper's figure by drone_awe (R. Anderson and T.
      Critchfield, 2019), values as stored (keys 'speed', 'power'); first added in commit
      a39e60330f70e5d583aabc427b16c649137db591 (2019-06-25) with the same values to 1e-14.
    uncertainty: >-
      digitisation error not stated by drone_awe; the points lie -8 % to +2.4 % from the
      authors' own fit, the two points at 13.29 and 13.51 m/s differ by 8.6 %: take about
      +-5 % as the noise of one point above 13 m/s.
  chang2016_digitised:
    kind: points
    quantity: current
    unit: A
    citation: >-
      K. Chang, P. Rammos, S. A. Wilkerson, M. Bundy and S. A. Gadsden, "LiPo battery energy
      studies for improved flight performance of unmanned aerial systems", Proc. SPIE 9837,
      98370W (2016), doi:10.1117/12.2223352 (citation as given in drone_awe's README; the
      paper itself was not read)
    vehicle: "small quadrotor, identity and mass NOT confirmed (drone_awe models it with its generic 1.3 kg, 3S, 10 x 4.7 in quad: its assumption, not a source value)"
    test: "flight test, battery current at steady speed (details not read)"
    speed_type: "as plotted: airspeed or ground speed not stated; wind unknown"
    repository: github.com/rymanderson/drone_awe
    commit: 396ed030f277a96365c7cbfaffb3d2006e5b12a8
    path: drone_awe/params/Validation/Chang2016/data.txt
    licence: MIT
    copyright: "Copyright 2019 Ryan Anderson and Tyler Critchfield"
    how_obtained: >-
      third-party digitisation of the paper's figure by drone_awe, values as stored (keys
      'speed', 'current'); first added in commit aefe70a429f67c5a71036282a771430da28c4e3c
      (2019-06-25) with the same values to 1e-14.
    uncertainty: >-
      digitisation error not stated; vehicle unconfirmed; current, not power: its ratio equals
      the power ratio only at constant pack voltage (the comparison converts the model's power
      to current through the model's own battery, at one state of charge).
