# jawOpen = 1.0: the widest sung /a/. Servo horn angles in degrees. The jaw also slides forward a little
# (as the condyles do at full opening): MediaPipe reads the open mouth ~0.05 higher with it.
units: degrees
servos:
  jaw_open: 90
  jaw_forward: 20
  lower_lip_depress_l: 18
  lower_lip_depress_r: 18
  upper_lip_raise_l: 6
  upper_lip_raise_r: 6
