# The instrumented research DJI Matrice 100 of Rodrigues et al. (2021): the vehicle that flew the
# 209 flights of Experiment 1. Same airframe, motors, propellers and battery type as m100.yaml;
# heavier by its logging kit. Every other value is inherited from m100.yaml.
extends: m100
name: m100_rodrigues
description: "DJI Matrice 100 as instrumented by Rodrigues et al. (2021): 3.71 kg without payload (validation vehicle)"
notes: |
  Mass: 3.71 kg without payload is the value the data set's authors use for this vehicle in
  their own code (castacks/cvar-energy-risk-deep-model, liu_model.py "M = 3.71  # Empty Mass of
  the drone (kg)", B. Wagner 2019, and QuadSim.py mass=3.71); the Sci. Data article itself could
  not be read offline (see sim/vehicle/platforms/SOURCES.md). It is above DJI's 3.6 kg maximum
  take-off mass (4.21 kg with the 500 g payload); a plausible make-up is the dual-battery
  configuration (DJI: 3267 g with two TB48D) plus ~0.44 kg of logging kit (FT205 anemometer,
  MicroStrain 3DM-GX5-45, Mauch PL-200 sensor, Raspberry Pi Zero W, mounts, parcel holder), but
  the data set does not say which battery was flown. The battery model only sets the terminal
  voltage; Experiment 1 compares terminal power (Eq. (1)), so the pack choice does not change
  its energies. Hover thrust share at 4.46 kg (750 g payload): 0.68 of 4 x 16 N.
mass_kg: {value: 3.71, source: "Rodrigues et al. data set authors' code (castacks/cvar-energy-risk-deep-model liu_model.py and QuadSim.py, M = 3.71 kg empty mass of the instrumented M100); not confirmed in the article text (SOURCES.md)"}
avionics_power_w: {value: 20.0, source: "engineering estimate (prior of the calibration, 20 +- 10 W): DJI N1 flight controller, Lightbridge datalink and GPS (~10-15 W), Raspberry Pi Zero W logger (~1 W), FT205 anemometer, 3DM-GX5-45 and sensor boards (~2-3 W)"}
