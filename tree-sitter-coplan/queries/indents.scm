; Indentation (nvim-treesitter style). Section bodies, relation bodies,
; termination lists and interpolation blocks are indented one level; the
; closing keyword of an interpolation block goes back to the opening line's
; level.
[
  (graph_section)
  (relations_section)
  (global_constraint_section)
  (termination_conditions_section)
  (relation_item)
  (termination_clause)
  (termination_item)
  (interpolation_constraint)
] @indent.begin

(interpolation_constraint
  end: (interpolation_end) @indent.branch)

(argument_list
  ")" @indent.branch @indent.end)

(pose_literal
  ")" @indent.branch @indent.end)

(vector_literal
  ")" @indent.branch @indent.end)

[
  (argument_list)
  (pose_literal)
  (vector_literal)
] @indent.begin

(comment) @indent.auto
