# DJI Matrice 100 with two TB48D batteries in parallel (DJI "Payload & Flight Time" table), for
# the manufacturer check. Everything not listed is inherited from m100.yaml.
extends: m100
name: m100_dual_tb48d
description: "DJI Matrice 100 with two TB48D batteries (3267 g take-off mass, DJI SDK documentation)"
notes: |
  Two TB48D in parallel: 11.4 Ah at 22.8 V nominal (259.92 Wh), 1352 g; the dual-battery frame
  weighs 1915 g. Pack resistances halve, the RC capacitance doubles (parallel packs).
mass_kg: {value: 3.267, source: "DJI Mobile SDK documentation, Payload & Flight Time table: Matrice 100 with two TB48D, 3267 g (SOURCES.md)"}
battery:
  capacity_ah: {value: 11.4, source: "two DJI TB48D (5700 mAh each) in parallel"}
  mass_kg: {value: 1.352, source: "DJI Payload & Flight Time table: 2 x TB48D 1352 g (included in mass_kg)"}
  rated_energy_wh: {value: 259.92, source: "2 x 129.96 Wh (TB48D: 5700 mAh at 22.8 V)"}
  r0_ohm: {value: 0.021, source: "two TB48D packs (0.042 ohm each, m100.yaml) in parallel"}
  r1_ohm: {value: 0.0125, source: "two TB48D packs (0.025 ohm each) in parallel"}
  c1_farad: {value: 2400.0, source: "two TB48D packs (1200 F each) in parallel"}
