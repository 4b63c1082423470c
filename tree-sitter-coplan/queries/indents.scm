; Indentation (nvim-treesitter style). Section bodies, relation bodies,
; termination lists and interpolation blocks are indented one level; the
; closing keyword of an interpolation block, and the line after it, go back
; to the opening line's level.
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

; The line after END_INTERPOLATED is back at the level of the opening line.
(interpolation_constraint
  end: (interpolation_end) @indent.branch @indent.dedent)

; A literal or argument list that spans lines: its closing parenthesis goes
; back to the opening line's level, and the line after it is indented by what
; follows (@indent.end). Only for such multi-line lists: after a one-line
; `(…)` the line below is indented by the enclosing relation and section, also
; at the end of the file, where no node follows.
((argument_list
  ")" @indent.branch @indent.end) @_multi_line
  (#match? @_multi_line "\n"))

((pose_literal
  ")" @indent.branch @indent.end) @_multi_line
  (#match? @_multi_line "\n"))

((vector_literal
  ")" @indent.branch @indent.end) @_multi_line
  (#match? @_multi_line "\n"))

; A constraint that ends in `AND`/`OR` while its right side is not typed yet
; is an ERROR: the next line continues the constraint, one level in.
((ERROR
  ["AND" "OR"] .) @indent.begin
  (#set! indent.immediate 1))

[
  (argument_list)
  (pose_literal)
  (vector_literal)
] @indent.begin

(comment) @indent.auto
