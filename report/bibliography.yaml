# Reference list of the report: key -> formatted entry (cited in templates with {{ cite("key") }};
# only cited entries are printed, numbered in order of first citation).
choi2026: >-
  S.-H. Choi, "Optimal Cruise Speeds and Environmental Effects on Energy Consumption of Multirotor
  UAVs for Last-Mile Delivery", Preprints.org, 2026, doi:10.20944/preprints202604.0751.v1.
rodrigues2021paper: >-
  T. A. Rodrigues, J. Patrikar, A. Choudhry, J. Feldgoise, V. Arcot, A. Gahlaut, S. Lau, B. Moon,
  B. Wagner, H. S. Matthews, S. Scherer, C. Samaras, "In-flight positional and energy use data set
  of a DJI Matrice 100 quadcopter for small package delivery", Scientific Data 8, 155 (2021),
  doi:10.1038/s41597-021-00930-x.
rodrigues2021data: >-
  T. A. Rodrigues et al., "Data Collected with Package Delivery Quadcopter Drone", Carnegie Mellon
  University, KiltHub (figshare) article 12683453, 2021, doi:10.1184/R1/12683453, licence CC BY 4.0.
abeywickrama2018: >-
  H. V. Abeywickrama, B. A. Jayawickrama, Y. He, E. Dutkiewicz, "Comprehensive energy consumption
  model for unmanned aerial vehicles, based on empirical studies of battery performance",
  IEEE Access 6, 58383–58394 (2018), doi:10.1109/ACCESS.2018.2875040.
koster2021snakemake: >-
  F. Mölder, K. P. Jablonski, B. Letcher, M. B. Hall, C. H. Tomkins-Tinch, V. Sochat, J. Forster,
  S. Lee, S. O. Twardziok, A. Kanitz, A. Wilm, M. Holtgrewe, S. Rahmann, S. Nahnsen, J. Köster,
  "Sustainable data analysis with Snakemake", F1000Research 10, 33 (2021),
  doi:10.12688/f1000research.29032.2.
liu2017: >-
  Z. Liu, R. Sengupta, A. Kurzhanskiy, "A power consumption model for multi-rotor small unmanned
  aircraft systems", 2017 International Conference on Unmanned Aircraft Systems (ICUAS),
  pp. 310–315, doi:10.1109/ICUAS.2017.7991310.
stolaroff2018: >-
  J. K. Stolaroff, C. Samaras, E. R. O'Neill, A. Lubers, A. S. Mitchell, D. Ceperley, "Energy use
  and life cycle greenhouse gas emissions of drones for commercial package delivery", Nature
  Communications 9, 409 (2018), doi:10.1038/s41467-017-02411-5.
dorling2017: >-
  K. Dorling, J. Heinrichs, G. G. Messier, S. Magierowski, "Vehicle routing problems for drone
  delivery", IEEE Transactions on Systems, Man, and Cybernetics: Systems 47(1), 70–85 (2017),
  doi:10.1109/TSMC.2016.2582745.
dandrea2014: >-
  R. D'Andrea, "Guest editorial: Can drones deliver?", IEEE Transactions on Automation Science
  and Engineering 11(3), 647–648 (2014), doi:10.1109/TASE.2014.2326952.
kirschstein2020: >-
  T. Kirschstein, "Comparison of energy demands of drone-based and ground-based parcel delivery
  services", Transportation Research Part D 78, 102209 (2020), doi:10.1016/j.trd.2019.102209.
# Cited as given in issue 14 (profile multiplier 1 + 3 mu^2); the corrigendum itself could not be
# read offline (sim/models/peers/README.md).
kirschstein2022: >-
  T. Kirschstein, "Corrigendum to 'Comparison of energy demands of drone-based and ground-based
  parcel delivery services' [Transp. Res. Part D 78 (2020) 102209]", Transportation Research
  Part D 111, 103457 (2022), doi:10.1016/j.trd.2022.103457.
schuirmann1987: >-
  D. J. Schuirmann, "A comparison of the two one-sided tests procedure and the power approach for
  assessing the equivalence of average bioavailability", Journal of Pharmacokinetics and
  Biopharmaceutics 15(6), 657–680 (1987), doi:10.1007/BF01068419.
todorov2012mujoco: >-
  E. Todorov, T. Erez, Y. Tassa, "MuJoCo: A physics engine for model-based control", 2012
  IEEE/RSJ International Conference on Intelligent Robots and Systems (IROS), pp. 5026–5033,
  doi:10.1109/IROS.2012.6386109.
px4: >-
  L. Meier, D. Honegger, M. Pollefeys, "PX4: A node-based multithreaded open source robotics
  framework for deeply embedded platforms", 2015 IEEE International Conference on Robotics and
  Automation (ICRA), pp. 6235–6240, doi:10.1109/ICRA.2015.7140074.
lee2010geometric: >-
  T. Lee, M. Leok, N. H. McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)",
  49th IEEE Conference on Decision and Control (CDC), 2010, pp. 5420–5425,
  doi:10.1109/CDC.2010.5717652.
leishman2006: >-
  J. G. Leishman, Principles of Helicopter Aerodynamics, 2nd ed., Cambridge University Press,
  2006.
martin2010: >-
  P. Martin, E. Salaün, "The true role of accelerometer feedback in quadrotor control", 2010 IEEE
  International Conference on Robotics and Automation (ICRA), pp. 1623–1629,
  doi:10.1109/ROBOT.2010.5509980.
drela2007: >-
  M. Drela, "First-order DC electric motor model", MIT Aeronautics and Astronautics, 2007.
russell2016: >-
  C. Russell, J. Jung, G. Willink, B. Glasner, "Wind Tunnel and Hover Performance Test Results for
  Multicopter UAS Vehicles", AHS International 72nd Annual Forum, West Palm Beach, 2016 (NASA
  NTRS 20160007399).
difranco2016: >-
  C. Di Franco, G. Buttazzo, "Coverage path planning for UAVs photogrammetry with energy and
  resolution constraints", Journal of Intelligent & Robotic Systems 83, 445–462 (2016),
  doi:10.1007/s10846-016-0348-x.
chang2016: >-
  K. Chang, P. Rammos, S. A. Wilkerson, M. Bundy, S. A. Gadsden, "LiPo battery energy studies for
  improved flight performance of unmanned aerial systems", Proc. SPIE 9837, 98370W (2016),
  doi:10.1117/12.2223352.
mil8785c: >-
  MIL-F-8785C, Military Specification: Flying Qualities of Piloted Airplanes, US Department of
  Defense, 1980 (the Dryden turbulence model, sec. 3.7).
