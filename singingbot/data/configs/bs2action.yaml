# BS2Action mapping for Hobbs (29 face + 3 neck motors): the paper's semantic piecewise functions.
# Each anchor is the robot pose an animator would set for that blendshape alone at that intensity;
# its contribution is (pose - rest) for the motors it names, interpolated linearly between anchors
# (intensity 0 contributes nothing; beyond the last anchor the contribution holds).
# Inline poses are normalized commands in [0, 1]; pose files may give servo angles in degrees.
# Hand-made; bs2action_calibrated.yaml holds these numbers tuned against the rendered face.
description: Hobbs BS2Action v1 (hand-made, untuned)
robot: hobbs.yaml
rest: {}  # overrides of configs/hobbs.yaml's rest pose (the one rest pose); none
units: normalized

blendshapes:
  # Eyelids. MediaPipe's eyeBlink saturates near 0.8 for a shut eye, so the lid is fully shut there.
  eyeBlinkLeft:
    - {intensity: 0.4, pose: {upper_lid_l: 0.45}}
    - {intensity: 0.8, pose: {upper_lid_l: 1.0}}
  eyeBlinkRight:
    - {intensity: 0.4, pose: {upper_lid_r: 0.45}}
    - {intensity: 0.8, pose: {upper_lid_r: 1.0}}
  eyeSquintLeft:
    - {intensity: 1.0, pose: {lower_lid_l: 0.8, cheek_raise_l: 0.2, upper_lid_l: 0.35}}
  eyeSquintRight:
    - {intensity: 1.0, pose: {lower_lid_r: 0.8, cheek_raise_r: 0.2, upper_lid_r: 0.35}}
  eyeWideLeft:
    - {intensity: 1.0, pose: {upper_lid_l: 0.0, brow_outer_up_l: 0.2}}
  eyeWideRight:
    - {intensity: 1.0, pose: {upper_lid_r: 0.0, brow_outer_up_r: 0.2}}

  # Jaw. Denser anchors at small openings, where most sung consonant-vowel transitions happen.
  jawOpen:
    - {intensity: 0.15, pose: {jaw_open: 0.18, lower_lip_depress_l: 0.05, lower_lip_depress_r: 0.05}}
    - {intensity: 0.5, pose: {jaw_open: 0.55, lower_lip_depress_l: 0.15, lower_lip_depress_r: 0.15}}
    - {intensity: 1.0, pose: poses/jaw_open_100.yaml}
  jawForward:
    - {intensity: 1.0, pose: {jaw_forward: 1.0}}
  jawLeft:
    - {intensity: 1.0, pose: {jaw_lateral: 1.0}}
  jawRight:
    - {intensity: 1.0, pose: {jaw_lateral: 0.0}}

  # Lips.
  mouthClose:
    - {intensity: 1.0, pose: {lip_pucker: 0.25}}
  # Funnel is an open, rounded pucker: both lips lifted off each other around a small jaw opening
  # (with the lips only pushed forward MediaPipe reads mouthPucker instead).
  mouthFunnel:
    - {intensity: 0.5, pose: {lip_pucker: 0.8, jaw_open: 0.25, upper_lip_raise_l: 0.6, upper_lip_raise_r: 0.6, lower_lip_depress_l: 0.3, lower_lip_depress_r: 0.3}}
    - {intensity: 1.0, pose: {lip_pucker: 1.0, jaw_open: 0.4, upper_lip_raise_l: 1.0, upper_lip_raise_r: 1.0, lower_lip_depress_l: 0.2, lower_lip_depress_r: 0.2}}
  mouthPucker:
    - {intensity: 1.0, pose: {lip_pucker: 1.0}}
  mouthLeft:
    - {intensity: 1.0, pose: {mouth_stretch_l: 0.4, mouth_corner_pull_l: 0.1}}
  mouthRight:
    - {intensity: 1.0, pose: {mouth_stretch_r: 0.4, mouth_corner_pull_r: 0.1}}
  mouthSmileLeft:
    - {intensity: 0.5, pose: {mouth_corner_pull_l: 0.45, cheek_raise_l: 0.15}}
    - {intensity: 1.0, pose: {mouth_corner_pull_l: 1.0, cheek_raise_l: 0.8, upper_lip_raise_l: 0.3, lower_lid_l: 0.2}}
  mouthSmileRight:
    - {intensity: 0.5, pose: {mouth_corner_pull_r: 0.45, cheek_raise_r: 0.15}}
    - {intensity: 1.0, pose: {mouth_corner_pull_r: 1.0, cheek_raise_r: 0.8, upper_lip_raise_r: 0.3, lower_lid_r: 0.2}}
  mouthFrownLeft:
    - {intensity: 1.0, pose: {mouth_corner_depress_l: 1.0}}
  mouthFrownRight:
    - {intensity: 1.0, pose: {mouth_corner_depress_r: 1.0}}
  mouthDimpleLeft:
    - {intensity: 1.0, pose: {mouth_stretch_l: 0.3, mouth_corner_pull_l: 0.15}}
  mouthDimpleRight:
    - {intensity: 1.0, pose: {mouth_stretch_r: 0.3, mouth_corner_pull_r: 0.15}}
  mouthStretchLeft:
    - {intensity: 0.5, pose: {mouth_stretch_l: 0.5, lower_lip_depress_l: 0.45, mouth_corner_depress_l: 0.15}}
    - {intensity: 1.0, pose: {mouth_stretch_l: 1.0, lower_lip_depress_l: 0.9, mouth_corner_depress_l: 0.3}}
  mouthStretchRight:
    - {intensity: 0.5, pose: {mouth_stretch_r: 0.5, lower_lip_depress_r: 0.45, mouth_corner_depress_r: 0.15}}
    - {intensity: 1.0, pose: {mouth_stretch_r: 1.0, lower_lip_depress_r: 0.9, mouth_corner_depress_r: 0.3}}
  mouthShrugLower:
    - {intensity: 1.0, pose: {jaw_forward: 0.25, lip_pucker: 0.2}}
  mouthShrugUpper:
    - {intensity: 1.0, pose: {upper_lip_raise_l: 0.3, upper_lip_raise_r: 0.3}}
  mouthPressLeft:
    - {intensity: 1.0, pose: {mouth_stretch_l: 0.2}}
  mouthPressRight:
    - {intensity: 1.0, pose: {mouth_stretch_r: 0.2}}
  mouthLowerDownLeft:
    - {intensity: 1.0, pose: {lower_lip_depress_l: 1.0}}
  mouthLowerDownRight:
    - {intensity: 1.0, pose: {lower_lip_depress_r: 1.0}}
  mouthUpperUpLeft:
    - {intensity: 1.0, pose: {upper_lip_raise_l: 1.0}}
  mouthUpperUpRight:
    - {intensity: 1.0, pose: {upper_lip_raise_r: 1.0}}

  # Brows. browInnerUp is one blendshape for both sides, so it drives both inner-brow motors.
  browDownLeft:
    - {intensity: 0.5, pose: {brow_down_l: 0.5}}
    - {intensity: 1.0, pose: {brow_down_l: 1.0}}
  browDownRight:
    - {intensity: 0.5, pose: {brow_down_r: 0.5}}
    - {intensity: 1.0, pose: {brow_down_r: 1.0}}
  browInnerUp:
    - {intensity: 0.5, pose: {brow_inner_up_l: 0.5, brow_inner_up_r: 0.5}}
    - {intensity: 1.0, pose: {brow_inner_up_l: 1.0, brow_inner_up_r: 1.0}}
  browOuterUpLeft:
    - {intensity: 0.5, pose: {brow_outer_up_l: 0.5}}
    - {intensity: 1.0, pose: {brow_outer_up_l: 1.0}}
  browOuterUpRight:
    - {intensity: 0.5, pose: {brow_outer_up_r: 0.5}}
    - {intensity: 1.0, pose: {brow_outer_up_r: 1.0}}

  # Cheeks.
  cheekSquintLeft:
    - {intensity: 1.0, pose: {cheek_raise_l: 1.0, lower_lid_l: 0.3}}
  cheekSquintRight:
    - {intensity: 1.0, pose: {cheek_raise_r: 1.0, lower_lid_r: 0.3}}

# Left/right blendshapes that one actuator serves: the input is the mean of the pair (paper, Sec. III-B).
merged:
  noseSneer:
    inputs: [noseSneerLeft, noseSneerRight]
    anchors:
      - {intensity: 1.0, pose: {nose_sneer: 1.0, upper_lip_raise_l: 0.3, upper_lip_raise_r: 0.3}}
  # The two eyeballs share eye_yaw / eye_pitch. Looking to the subject's left is the left eye
  # looking out and the right eye looking in.
  gazeLeft:
    inputs: [eyeLookOutLeft, eyeLookInRight]
    anchors:
      - {intensity: 1.0, pose: {eye_yaw: 1.0}}
  gazeRight:
    inputs: [eyeLookInLeft, eyeLookOutRight]
    anchors:
      - {intensity: 1.0, pose: {eye_yaw: 0.0}}
  gazeUp:
    inputs: [eyeLookUpLeft, eyeLookUpRight]
    anchors:
      - {intensity: 1.0, pose: {eye_pitch: 1.0}}
  gazeDown:
    inputs: [eyeLookDownLeft, eyeLookDownRight]
    anchors:
      - {intensity: 1.0, pose: {eye_pitch: 0.0, upper_lid_l: 0.35, upper_lid_r: 0.35}}

excluded:
  cheekPuff: no actuator can inflate the cheeks
  tongueOut: Hobbs has no tongue
  mouthRollLower: no actuator rolls the lower lip inward
  mouthRollUpper: no actuator rolls the upper lip inward

# Head pose (radians, from the driving source) -> neck servos: command = rest + scale * angle / span.
neck:
  neck_yaw: {source: head_yaw, scale: 1.0, limits: [0.05, 0.95]}
  neck_pitch: {source: head_pitch, scale: 1.0, limits: [0.1, 0.9]}
  neck_roll: {source: head_roll, scale: 1.0, limits: [0.1, 0.9]}
