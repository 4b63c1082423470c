; Scopes, definitions and references. The whole task is one scope: frames
; (EFFECTOR / OBJECT / FRAME lines) and relations (GRAPH edges) are declared in
; GRAPH and referred to elsewhere; single termination conditions are declared
; in TERMINATION lists and referred to in TERMINATION_CONDITIONS.

(source_file) @local.scope

(frame_declaration
  name: (identifier) @local.definition.type)

(edge_declaration
  name: (identifier) @local.definition.function)

(termination_item
  name: (identifier) @local.definition.constant)

(overall_condition_item
  name: (identifier) @local.definition.constant)

(edge_declaration
  source: (identifier) @local.reference)

(edge_declaration
  target: (identifier) @local.reference)

(relation_item
  name: (identifier) @local.reference)

(member_expression
  object: (identifier) @local.reference)

(condition_reference
  (identifier) @local.reference)

[
  (comparison_constraint (identifier) @local.reference)
  (range_constraint (identifier) @local.reference)
  (binary_expression (identifier) @local.reference)
  (unary_expression (identifier) @local.reference)
  (parenthesized_expression (identifier) @local.reference)
  (argument_list (identifier) @local.reference)
]
