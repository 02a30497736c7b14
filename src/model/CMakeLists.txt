# vantage::model: the domain as plain values (scenario, targets with bodies and tags, robots,
# batteries, tag bundles) and the geometry of tags on bodies. No file format.
vantage_module(model
  SOURCES body_frames.cc camera_trajectory.cc energy.cc frame_tree.cc localization.cc scenario.cc
    tag_bundle.cc
  PUBLIC vantage::core vantage::placement)
