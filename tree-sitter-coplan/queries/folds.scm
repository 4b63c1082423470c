; Folds: sections, relations, termination lists, interpolation blocks.
[
  (graph_section)
  (relations_section)
  (global_constraint_section)
  (termination_conditions_section)
  (relation_item)
  (termination_clause)
  (termination_item)
  (interpolation_constraint)
] @fold
