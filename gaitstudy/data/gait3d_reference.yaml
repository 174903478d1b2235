description: 'tracking reference of the 3D gait problem (eq 4.14b): 17 joint angles (deg) and 6 GRF components
  (BW) over one right-heel-strike cycle, 100 points; see gaitstudy/model/osim/reference_gait3d.py and
  gaitstudy/data/README.md'
script: tools/gait3d_reference/make_gait3d_reference.py
duration_s: 1.228014
speed_m_per_s: 1.1326
mass_kg: 72.6
height_m: 1.822
gravity_m_per_s2: 9.80665
body_weight_n: 711.963
treadmill:
  belt_speed_m_per_s: 1.1343
  pelvis_drift_m_per_s: -0.0017
  stances_used:
  - r 0.618-1.409 s
  - l 1.245-2.017 s
cycles:
  angles:
  - start_s: 0.6182
    duration_s: 1.234
  - start_s: 1.8522
    duration_s: 1.222
  grf:
  - start_s: 0.6182
    duration_s: 1.234
  right_heel_strikes_plate_s:
  - 0.6182
  - 1.8522
  right_heel_strikes_kinematic_s:
  - 3.0742
  left_heel_strikes_plate_s:
  - 1.2452
  - 2.4588
  threshold_n: 20.0
  knee_peak_to_strike_lag_s: 0.0313
  knee_peak_to_strike_lags_s:
  - 0.029
  - 0.0356
  - 0.0292
strides:
  angles: 2
  grf: 1
sd_rule: 'max(sample SD between strides (ddof 1), floor); floor 0.1 rad (5.7296 deg) for angles (dissertation
  line 1153), 0.05 BW for GRF (smallest SD in Winter''s GRF data); one stride: the floor'
sources:
- file: subject01_walk1_ik.mot
  sha256: 1b58484bbee8307698dda2ac68c8ceaf50761d051dec12119188f4c358e2f42b
- file: subject01_walk1_grf.mot
  sha256: c3b5b46c64e958832f402687c328ca0f6fe132ebd8ccdf613600c5422d4a2a81
- file: subject01_walk1_grf.xml
  sha256: 5de34ed574eac4bcca75cd8a675291a42cc194bfb331ce52bcf3e4a1ede9e205
- file: subject01.osim
  sha256: efc015c5e21a741d457c6bcaf81f37d4e1a988f73f0bef573776aca05d33f1fb
- file: subject01_walk1.trc
  sha256: b7ff1d0fee39a6b035f898b38c55d4f58ac3c941be5f83c3b4849e9bc5f9aad4
- file: subject01_static.trc
  sha256: 8e55e20f0f468df98429c895a094135316adba3e9b475a75096a91da18c5bdf7
origin: opensim-org/opensim-models @ 20a888b9655e, the Gait2392 example (subject01), copied unchanged
  to /work/shared/models/gait2392_walk/
