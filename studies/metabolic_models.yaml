# Chapter V's comparison of seven metabolic models with measured energy expenditure (section 5.2)
# on the bundled SYNTHETIC example (gaitstudy/data/lab_example/README.md): 4 subjects x 3 speeds.
# Made by tools/lab_example/make_lab_example.py; `gaitstudy report` writes Table V and figures 29-31.
name: metabolic_models
description: Seven metabolic models against measured cost (section 5.2), bundled synthetic example
task: lab_trial
options:
  data_folder: ../gaitstudy/data/lab_example
  trial:
    plates: {r: plate1, l: plate2}
    axes: {forward: +X, up: +Z}
    marker_names:
      shoulder_r: R.Shoulder
      hip_r: R.Trochanter
      knee_r: R.Knee
      ankle_r: R.Ankle
      heel_r: R.Heel
      toe_r: R.MT5
      shoulder_l: L.Shoulder
      hip_l: L.Trochanter
      knee_l: L.Knee
      ankle_l: L.Ankle
      heel_l: L.Heel
      toe_l: L.MT5
  processing: {cutoff_hz: 6, segments: winter, points: 100}
factors:
  - name: trial
    levels:
      - name: S01_slow
        options:
          trial:
            subject: S01
            type: 0.8 m/s level
            height_m: 1.65
            mass_kg: 60
            speed_m_per_s: 0.8
            markers: S01/slow.c3d
            gas: S01/slow_gas.csv
            rest_gas: S01/rest_gas.csv
      - name: S01_medium
        options:
          trial:
            subject: S01
            type: 1.05 m/s level
            height_m: 1.65
            mass_kg: 60
            speed_m_per_s: 1.05
            markers: S01/medium.c3d
            gas: S01/medium_gas.csv
            rest_gas: S01/rest_gas.csv
      - name: S01_normal
        options:
          trial:
            subject: S01
            type: 1.3 m/s level
            height_m: 1.65
            mass_kg: 60
            speed_m_per_s: 1.3
            markers: S01/normal.c3d
            gas: S01/normal_gas.csv
            rest_gas: S01/rest_gas.csv
      - name: S02_slow
        options:
          trial:
            subject: S02
            type: 0.8 m/s level
            height_m: 1.72
            mass_kg: 68
            speed_m_per_s: 0.8
            markers: S02/slow.c3d
            gas: S02/slow_gas.csv
            rest_gas: S02/rest_gas.csv
      - name: S02_medium
        options:
          trial:
            subject: S02
            type: 1.05 m/s level
            height_m: 1.72
            mass_kg: 68
            speed_m_per_s: 1.05
            markers: S02/medium.c3d
            gas: S02/medium_gas.csv
            rest_gas: S02/rest_gas.csv
      - name: S02_normal
        options:
          trial:
            subject: S02
            type: 1.3 m/s level
            height_m: 1.72
            mass_kg: 68
            speed_m_per_s: 1.3
            markers: S02/normal.c3d
            gas: S02/normal_gas.csv
            rest_gas: S02/rest_gas.csv
      - name: S03_slow
        options:
          trial:
            subject: S03
            type: 0.8 m/s level
            height_m: 1.8
            mass_kg: 75
            speed_m_per_s: 0.8
            markers: S03/slow.c3d
            gas: S03/slow_gas.csv
            rest_gas: S03/rest_gas.csv
      - name: S03_medium
        options:
          trial:
            subject: S03
            type: 1.05 m/s level
            height_m: 1.8
            mass_kg: 75
            speed_m_per_s: 1.05
            markers: S03/medium.c3d
            gas: S03/medium_gas.csv
            rest_gas: S03/rest_gas.csv
      - name: S03_normal
        options:
          trial:
            subject: S03
            type: 1.3 m/s level
            height_m: 1.8
            mass_kg: 75
            speed_m_per_s: 1.3
            markers: S03/normal.c3d
            gas: S03/normal_gas.csv
            rest_gas: S03/rest_gas.csv
      - name: S04_slow
        options:
          trial:
            subject: S04
            type: 0.8 m/s level
            height_m: 1.88
            mass_kg: 85
            speed_m_per_s: 0.8
            markers: S04/slow.c3d
            gas: S04/slow_gas.csv
            rest_gas: S04/rest_gas.csv
      - name: S04_medium
        options:
          trial:
            subject: S04
            type: 1.05 m/s level
            height_m: 1.88
            mass_kg: 85
            speed_m_per_s: 1.05
            markers: S04/medium.c3d
            gas: S04/medium_gas.csv
            rest_gas: S04/rest_gas.csv
      - name: S04_normal
        options:
          trial:
            subject: S04
            type: 1.3 m/s level
            height_m: 1.88
            mass_kg: 85
            speed_m_per_s: 1.3
            markers: S04/normal.c3d
            gas: S04/normal_gas.csv
            rest_gas: S04/rest_gas.csv
