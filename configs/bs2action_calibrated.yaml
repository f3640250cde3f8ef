# BS2Action mapping written by singingbot (calibrated from bs2action.yaml on the MuJoCo head); edit freely.
description: calibrated from bs2action.yaml on the MuJoCo head
robot: hobbs.yaml
units: normalized
rest: {}
blendshapes:
  eyeBlinkLeft:
  - {intensity: 0.4, pose: {upper_lid_l: 0.6}}
  - {intensity: 0.6775, pose: {upper_lid_l: 0.9375}}
  eyeBlinkRight:
  - {intensity: 0.4, pose: {upper_lid_r: 0.6}}
  - {intensity: 0.6775, pose: {upper_lid_r: 0.9375}}
  eyeSquintLeft:
  - {intensity: 1.0, pose: {upper_lid_l: 0.35, lower_lid_l: 0.8, cheek_raise_l: 0.2}}
  eyeSquintRight:
  - {intensity: 1.0, pose: {upper_lid_r: 0.35, lower_lid_r: 0.8, cheek_raise_r: 0.2}}
  eyeWideLeft:
  - {intensity: 1.0, pose: {brow_outer_up_l: 0.2, upper_lid_l: 0.0}}
  eyeWideRight:
  - {intensity: 1.0, pose: {brow_outer_up_r: 0.2, upper_lid_r: 0.0}}
  jawOpen:
  - {intensity: 0.15, pose: {upper_lip_raise_l: 0.0, upper_lip_raise_r: 0.0, lower_lip_depress_l: 0.2481, lower_lip_depress_r: 0.2481, jaw_open: 0.0}}
  - {intensity: 0.5, pose: {upper_lip_raise_l: 0.0938, upper_lip_raise_r: 0.0938, lower_lip_depress_l: 0.025, lower_lip_depress_r: 0.025, jaw_open: 0.3438}}
  - {intensity: 0.8671, pose: {upper_lip_raise_l: 0.1, upper_lip_raise_r: 0.1, lower_lip_depress_l: 0.55, lower_lip_depress_r: 0.55, jaw_open: 1.0}}
  jawForward:
  - {intensity: 1.0, pose: {jaw_forward: 1.0}}
  jawLeft:
  - {intensity: 1.0, pose: {jaw_lateral: 1.0}}
  jawRight:
  - {intensity: 1.0, pose: {jaw_lateral: 0.0}}
  mouthClose:
  - {intensity: 1.0, pose: {lip_pucker: 0.25}}
  mouthFunnel:
  - {intensity: 0.5, pose: {upper_lip_raise_l: 1.0, upper_lip_raise_r: 1.0, lower_lip_depress_l: 0.0, lower_lip_depress_r: 0.0, lip_pucker: 0.75, jaw_open: 0.0}}
  - {intensity: 0.6391, pose: {upper_lip_raise_l: 1.0, upper_lip_raise_r: 1.0, lower_lip_depress_l: 0.5625, lower_lip_depress_r: 0.5625, lip_pucker: 1.0, jaw_open: 0.525}}
  mouthPucker:
  - {intensity: 1.0, pose: {lip_pucker: 0.3125}}
  mouthLeft:
  - {intensity: 1.0, pose: {mouth_corner_pull_l: 0.1, mouth_stretch_l: 0.4}}
  mouthRight:
  - {intensity: 1.0, pose: {mouth_corner_pull_r: 0.1, mouth_stretch_r: 0.4}}
  mouthSmileLeft:
  - {intensity: 0.5, pose: {lower_lid_l: 0.0, cheek_raise_l: 0.2125, upper_lip_raise_l: 0.125, mouth_corner_pull_l: 0.45}}
  - {intensity: 1.0, pose: {lower_lid_l: 0.25, cheek_raise_l: 0.3, upper_lip_raise_l: 0.75, mouth_corner_pull_l: 1.0}}
  mouthSmileRight:
  - {intensity: 0.5, pose: {lower_lid_r: 0.0, cheek_raise_r: 0.2125, upper_lip_raise_r: 0.125, mouth_corner_pull_r: 0.45}}
  - {intensity: 1.0, pose: {lower_lid_r: 0.25, cheek_raise_r: 0.3, upper_lip_raise_r: 0.75, mouth_corner_pull_r: 1.0}}
  mouthFrownLeft:
  - {intensity: 1.0, pose: {mouth_corner_depress_l: 1.0}}
  mouthFrownRight:
  - {intensity: 1.0, pose: {mouth_corner_depress_r: 1.0}}
  mouthDimpleLeft:
  - {intensity: 1.0, pose: {mouth_corner_pull_l: 0.15, mouth_stretch_l: 0.3}}
  mouthDimpleRight:
  - {intensity: 1.0, pose: {mouth_corner_pull_r: 0.15, mouth_stretch_r: 0.3}}
  mouthStretchLeft:
  - {intensity: 0.8424, pose: {lower_lip_depress_l: 1.0, mouth_corner_depress_l: 0.3, mouth_stretch_l: 1.0}}
  mouthStretchRight:
  - {intensity: 0.8424, pose: {lower_lip_depress_r: 1.0, mouth_corner_depress_r: 0.3, mouth_stretch_r: 1.0}}
  mouthShrugLower:
  - {intensity: 1.0, pose: {lip_pucker: 0.2, jaw_forward: 0.25}}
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
  browDownLeft:
  - {intensity: 1.0, pose: {brow_down_l: 0.875}}
  browDownRight:
  - {intensity: 1.0, pose: {brow_down_r: 0.875}}
  browInnerUp:
  - {intensity: 0.8907, pose: {brow_inner_up_l: 0.8281, brow_inner_up_r: 0.8281}}
  browOuterUpLeft:
  - {intensity: 0.8758, pose: {brow_outer_up_l: 1.0}}
  browOuterUpRight:
  - {intensity: 0.8758, pose: {brow_outer_up_r: 1.0}}
  cheekSquintLeft:
  - {intensity: 1.0, pose: {lower_lid_l: 0.3, cheek_raise_l: 1.0}}
  cheekSquintRight:
  - {intensity: 1.0, pose: {lower_lid_r: 0.3, cheek_raise_r: 1.0}}
merged:
  noseSneer:
    inputs:
    - noseSneerLeft
    - noseSneerRight
    anchors:
    - {intensity: 1.0, pose: {nose_sneer: 0.2812, upper_lip_raise_l: 0.25, upper_lip_raise_r: 0.25}}
  gazeLeft:
    inputs:
    - eyeLookOutLeft
    - eyeLookInRight
    anchors:
    - {intensity: 1.0, pose: {eye_yaw: 1.0}}
  gazeRight:
    inputs:
    - eyeLookInLeft
    - eyeLookOutRight
    anchors:
    - {intensity: 1.0, pose: {eye_yaw: 0.0}}
  gazeUp:
    inputs:
    - eyeLookUpLeft
    - eyeLookUpRight
    anchors:
    - {intensity: 1.0, pose: {eye_pitch: 1.0}}
  gazeDown:
    inputs:
    - eyeLookDownLeft
    - eyeLookDownRight
    anchors:
    - {intensity: 1.0, pose: {upper_lid_l: 0.35, upper_lid_r: 0.35, eye_pitch: 0.0}}
excluded:
  cheekPuff: no actuator can inflate the cheeks
  tongueOut: Hobbs has no tongue
  mouthRollLower: no actuator rolls the lower lip inward
  mouthRollUpper: no actuator rolls the upper lip inward
neck:
  neck_yaw:
    source: head_yaw
    scale: 1.0
    limits:
    - 0.05
    - 0.95
  neck_pitch:
    source: head_pitch
    scale: 1.0
    limits:
    - 0.1
    - 0.9
  neck_roll:
    source: head_roll
    scale: 1.0
    limits:
    - 0.1
    - 0.9
