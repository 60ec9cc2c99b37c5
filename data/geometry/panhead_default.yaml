# The default panhead section for the 2D flow solver (keys of the panhead: section of a flow case;
# `panhead: {include: panhead_default}`), a DSA380-class high-speed panhead.
#
# Where the values come from. The paper gives no dimensions of its panhead, so these are
# representative of the double-strip panheads of 350 km/h pantographs in public descriptions,
# rounded; replace them with a drawing's values for a particular pantograph.
#   strip: carbon strip on its aluminium support, about 60 mm wide along the train and 50 mm
#     tall together; the crown's rounding is drawn as 12 mm chamfers.
#   strip_spacing_m: the two strips of such panheads sit 0.3-0.6 m apart (the range studied in
#     the literature on strip spacing, refs. [1, 2] of the paper); 0.40 m is taken.
#   strip_base_m: the contact wire hangs about 5.3 m above the rail and the roof is about 3.85 m
#     high, so the strips work about 1.45 m above the roof.
#   bracket: the panhead frame below the strips, about 100 mm along the train and 60 mm tall,
#     80 mm below the supports (the springs between them).
#   strip_span_m, bracket_span_m: the lengths across the track that carry the 2D section's
#     force per unit span: the carbon of each strip (about 1.2 m) and the frame (about 0.8 m).
strip:
  width_m: 0.06
  height_m: 0.05
  chamfer_m: 0.012
strip_spacing_m: 0.40
strip_base_m: 1.45
bracket:
  width_m: 0.10
  height_m: 0.06
  chamfer_m: 0.0
bracket_gap_m: 0.08
bracket_offset_m: 0.0
strip_span_m: 1.2
bracket_span_m: 0.8
