# Hobbs neutral face, as servo horn angles (degrees). Motors not listed rest where configs/hobbs.yaml says.
units: degrees
servos:
  upper_lid_l: 16      # lids relaxed, covering the top of the iris (0.2 of their range)
  upper_lid_r: 16
  eye_yaw: 0
  eye_pitch: 0
  jaw_open: 0
  jaw_lateral: 0
  neck_yaw: 0
  neck_pitch: 0
  neck_roll: 0
