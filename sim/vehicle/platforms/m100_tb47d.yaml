# DJI Matrice 100 with the standard TB47D battery (DJI "Payload & Flight Time" table), for the
# manufacturer check. Everything not listed is inherited from m100.yaml (TB48D configuration).
extends: m100
name: m100_tb47d
description: "DJI Matrice 100 with one TB47D battery (2355 g take-off mass, DJI SDK documentation)"
notes: |
  TB47D: 6S LiPo, 4500 mAh, 22.2 V nominal (4.20 V/cell full), 600 g, 99.9 Wh (DJI: "99 Wh").
  Pack resistances are scaled from the TB48D's by the capacity ratio (engineering estimate).
mass_kg: {value: 2.355, source: "DJI Mobile SDK documentation, Payload & Flight Time table: Matrice 100 with TB47D, 1755 g + 600 g = 2355 g (SOURCES.md)"}
battery:
  capacity_ah: {value: 4.5, source: "DJI TB47D: 4500 mAh (Rodrigues et al. data set README: standard battery 4500 mAh)"}
  mass_kg: {value: 0.6, source: "DJI Payload & Flight Time table: TB47D 600 g (included in mass_kg)"}
  cutoff_v_per_cell: {value: 3.2, source: "engineering estimate: loaded LiPo cut-off 3.3 V/cell (a 4.2 V/cell pack), lowered by 0.1 V because the rated-energy OCV table lies ~0.1 V below the Chen shape at low charge"}
  rated_energy_wh: {value: 99.9, source: "DJI TB47D: 4500 mAh at 22.2 V nominal = 99.9 Wh (DJI SDK documentation: 99 Wh)"}
  r0_ohm: {value: 0.0532, source: "engineering estimate: TB48D value 0.042 ohm x 5.7/4.5 (same cells, smaller capacity)"}
  r1_ohm: {value: 0.0317, source: "engineering estimate: ~ 0.6 R0"}
  c1_farad: {value: 950.0, source: "engineering estimate: RC time constant ~ 30 s"}
  ocv_v_per_cell:
    value: [1.831, 3.241, 3.4997, 3.5582, 3.5822, 3.6007, 3.6192, 3.6389, 3.6604, 3.684, 3.7103, 3.7394, 3.7719, 3.8082, 3.8486, 3.8936, 3.9434, 3.9986, 4.0595, 4.1265, 4.2]
    source: "Chen & Rincon-Mora (2006), IEEE Trans. Energy Convers. 21(2):504-511, Eq. (6) polymer Li-ion OCV fit (4.103 V full, 3.797 V mean), tabulated every 5 %, rescaled about full charge, v = 4.2 - 1.635 (4.103 - V(s)), so that full charge is 4.2 V and the mean is 3.7 V: the table stores the rated 99.9 Wh (engineering adjustment)"
