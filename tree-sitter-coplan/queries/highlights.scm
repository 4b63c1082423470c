; Highlights for the coplan task language (LANGUAGE.md).
;
; Capture names follow nvim-treesitter; `tree-sitter highlight` uses the same
; names (a theme styles what it knows). Neovim lets later patterns win,
; `tree-sitter highlight` the first one, so no node is captured by two
; patterns with different names: identifiers are classified by their parent
; and by `#any-of?` / `#match?` predicates that exclude each other.

; ------------------------------------------------------------------ comments

(comment) @comment

; ------------------------------------------------------------------ keywords

[
  "TASK"
  "ENVIRONMENT"
  "GRAPH"
  "RELATIONS"
  "GLOBAL_CONSTRAINT"
  "TERMINATION_CONDITIONS"
] @keyword.directive

"TERMINATION" @keyword

[
  "FIXED"
  "START"
  "GOAL"
  "ZIEL"
  "TRACK"
] @keyword

(interpolation_kind) @keyword
(interpolation_end) @keyword

(frame_kind) @keyword.type

[
  "AND"
  "OR"
  "NOT"
  "IN"
  "∈"
] @keyword.operator

; `T = 1`: the end of formal time
(end_condition
  "T" @variable.builtin)

; ----------------------------------------------------------------- operators

(comparison_operator) @operator

[
  "+"
  "-"
  "*"
  "/"
  "·"
  "×"
  "->"
  "→"
  "="
] @operator

(transpose) @operator

; --------------------------------------------------------------- punctuation

[
  "("
  ")"
  "["
  "]"
] @punctuation.bracket

[
  ","
  ":"
  "."
] @punctuation.delimiter

; ------------------------------------------------------------------ literals

(number) @number

(pi_literal) @constant.builtin

(unit) @type.builtin

; ------------------------------------------------------------- declarations

(task_section
  name: (identifier) @module)

(environment_section
  name: (identifier) @module)

(frame_declaration
  name: (identifier) @type)

(edge_declaration
  name: (identifier) @function)

(edge_declaration
  source: (identifier) @type)

(edge_declaration
  target: (identifier) @type)

(relation_item
  name: (identifier) @function)

(termination_item
  name: (identifier) @label)

(overall_condition_item
  name: (identifier) @label)

(condition_reference
  (identifier) @label)

(track_constraint
  dof: (identifier) @constant.builtin)

; ---------------------------------------------------------- builtin names

; Functions and measures: `SQRT(x)`, `DIST(a, b)`, `FORCE(TZ)`, `SPEED(TZ)`.
(call_expression
  function: (identifier) @function.builtin
  (#any-of? @function.builtin
    "FORCE" "TORQUE" "SPEED" "ACCELERATION" "DIST" "DISTANCE" "ANGLE" "CROSS"
    "EXP" "SQRT" "SIN" "COS" "TAN" "ACOS" "ASIN" "ATAN" "LOG"
    "sqrt" "exp" "sin" "cos" "tan" "acos" "asin" "atan" "log"))

; DOF selectors with a time argument: `TZ(t)`.
(call_expression
  function: (identifier) @variable.builtin
  (#match? @variable.builtin "^[TR][XYZ]$"))

; Any other call (an unknown function: the semantic phase reports it).
(call_expression
  function: (identifier) @function.call
  (#not-any-of? @function.call
    "FORCE" "TORQUE" "SPEED" "ACCELERATION" "DIST" "DISTANCE" "ANGLE" "CROSS"
    "EXP" "SQRT" "SIN" "COS" "TAN" "ACOS" "ASIN" "ATAN" "LOG"
    "sqrt" "exp" "sin" "cos" "tan" "acos" "asin" "atan" "log")
  (#not-match? @function.call "^[TR][XYZ]$"))

; `Kamera.Z_AXIS`, `Transport.ORIGIN`, `Transport.TZ(t)`: the object is a
; frame or relation, the member a component or a selector.
(member_expression
  object: (identifier) @type)

(member_expression
  member: (identifier) @constant.builtin
  (#any-of? @constant.builtin
    "ORIGIN" "X_VECTOR" "Y_VECTOR" "Z_VECTOR" "X_AXIS" "Y_AXIS" "Z_AXIS"
    "XY_PLANE" "XZ_PLANE" "YZ_PLANE"))

(member_expression
  member: (identifier) @variable.builtin
  (#match? @variable.builtin "^[TR][XYZ]$"))

(member_expression
  member: (identifier) @property
  (#not-any-of? @property
    "ORIGIN" "X_VECTOR" "Y_VECTOR" "Z_VECTOR" "X_AXIS" "Y_AXIS" "Z_AXIS"
    "XY_PLANE" "XZ_PLANE" "YZ_PLANE")
  (#not-match? @property "^[TR][XYZ]$"))

; Identifiers used as operands. Selectors and measures without arguments
; (`TZ = 1027`, `DURATION > 20 s`, `SPEED = 0.3 cm/s`, `FORCE(TZ)`, the time
; `t`), components of the relation's reference frame (`DIST(ORIGIN, …)`,
; `Z_VECTOR`) and the world frame are builtins; any other name is a free real
; variable (`v`, `F`, `breite`).
([
  (comparison_constraint (identifier) @variable.builtin)
  (range_constraint (identifier) @variable.builtin)
  (binary_expression (identifier) @variable.builtin)
  (unary_expression (identifier) @variable.builtin)
  (parenthesized_expression (identifier) @variable.builtin)
  (argument_list (identifier) @variable.builtin)
  (pose_literal (identifier) @variable.builtin)
  (vector_literal (identifier) @variable.builtin)
]
  (#any-of? @variable.builtin
    "TX" "TY" "TZ" "RX" "RY" "RZ" "DURATION" "SPEED" "ACCELERATION" "t"))

([
  (comparison_constraint (identifier) @constant.builtin)
  (range_constraint (identifier) @constant.builtin)
  (binary_expression (identifier) @constant.builtin)
  (unary_expression (identifier) @constant.builtin)
  (parenthesized_expression (identifier) @constant.builtin)
  (argument_list (identifier) @constant.builtin)
  (pose_literal (identifier) @constant.builtin)
  (vector_literal (identifier) @constant.builtin)
]
  (#any-of? @constant.builtin
    "ORIGIN" "X_VECTOR" "Y_VECTOR" "Z_VECTOR" "X_AXIS" "Y_AXIS" "Z_AXIS"
    "XY_PLANE" "XZ_PLANE" "YZ_PLANE" "Welt" "World"))

([
  (comparison_constraint (identifier) @variable)
  (range_constraint (identifier) @variable)
  (binary_expression (identifier) @variable)
  (unary_expression (identifier) @variable)
  (parenthesized_expression (identifier) @variable)
  (argument_list (identifier) @variable)
  (pose_literal (identifier) @variable)
  (vector_literal (identifier) @variable)
]
  (#not-any-of? @variable
    "TX" "TY" "TZ" "RX" "RY" "RZ" "DURATION" "SPEED" "ACCELERATION" "t"
    "ORIGIN" "X_VECTOR" "Y_VECTOR" "Z_VECTOR" "X_AXIS" "Y_AXIS" "Z_AXIS"
    "XY_PLANE" "XZ_PLANE" "YZ_PLANE" "Welt" "World"))
