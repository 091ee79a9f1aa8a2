# The simulator's world before body motion, road camber, kerbs and the
# KITTI-measured road-feature density (docs/results/road-features.md): a rigid
# body exactly ground_below_path_m above a road that is flat across, with
# ground texture at 0.15 points per m^2. Bit-identical to the earlier world
# (tests/sim: RigidBodyOnAFlatRoadIsTheReference, Scene.FacadesAndObjectsKeepTheirDistances).
# Use: fcvio bench --dataset sim --config config/sim-legacy-world.yaml ...
sim:
  trajectory:
    body:
      pitch_gain_deg_per_mps2: 0
      roll_gain_deg_per_mps2: 0
      heave_amplitude_m: 0
  scene:
    road_camber: 0
    kerb_height_m: 0
    ground_density_per_m2: 0.15
