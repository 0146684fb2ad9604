"""Experiment 1: held-out validation of the simulator on the DJI Matrice 100 route flights
(folds, calibration, closed-loop replays, tables, figures; method in README.md)."""
