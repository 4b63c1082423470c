/**
 * @file The coplan task language (LANGUAGE.md): tasks for cooperating manipulators.
 * @license MIT OR Apache-2.0
 *
 * Node names follow tree-sitter-rust's style: snake_case with a category
 * suffix, hidden supertypes start with `_`, and fields are reused across
 * rules (`name`, `body`, `value`, `left`, `right`, `operator`).
 *
 * Selectors, functions and measures (`TX(t)`, `FORCE(TZ)`, `DIST(a, b)`,
 * `Kamera.Z_AXIS`, `SPEED`) are parsed as ordinary calls, member accesses and
 * identifiers: the semantic phase knows which names exist and can say "did
 * you mean `Z_AXIS`" instead of failing with a syntax error.
 */

/// <reference types="tree-sitter-cli/dsl" />
// @ts-check

const PREC = {
  or: 1,
  and: 2,
  not: 3,
  compare: 4,
  additive: 5,
  multiplicative: 6,
  unary: 7,
  call: 8,
  member: 9,
};

const COMPARISON_OPERATORS = ['=', '<', '>', '<=', '>=', '<>', '≤', '≥', '≠'];

const INTERPOLATION_KINDS = [
  'LINEAR_INTERPOLATED',
  'QUADRATIC_INTERPOLATED',
  'CUBIC_INTERPOLATED',
  'SPLINE_INTERPOLATED',
];

const INTERPOLATION_ENDS = [
  'END_INTERPOLATED',
  'END_LINEAR_INTERPOLATED',
  'END_QUADRATIC_INTERPOLATED',
  'END_CUBIC_INTERPOLATED',
  'END_SPLINE_INTERPOLATED',
];

/**
 * @param {RuleOrLiteral} rule
 * @returns {SeqRule}
 */
function commaSep1(rule) {
  return seq(rule, repeat(seq(',', rule)));
}

/**
 * @param {RuleOrLiteral} rule
 * @returns {ChoiceRule}
 */
function commaSep(rule) {
  return optional(commaSep1(rule));
}

/**
 * `, rule` up to `flat` times as nested optionals, then a repetition: the
 * first items of a list become children of the list itself instead of entries
 * of tree-sitter's hidden repetition nodes (two reductions per item). Kept
 * small: items that are not reduced stay on the parse stack, and error
 * recovery only looks a limited depth down the stack for a place to resume.
 *
 * @param {RuleOrLiteral} rule
 * @param {number} flat
 * @returns {Rule}
 */
function commaTail(rule, flat) {
  if (flat === 0) {
    return repeat(seq(',', rule));
  }
  return optional(seq(',', rule, commaTail(rule, flat - 1)));
}

module.exports = grammar({
  name: 'coplan',

  // Blanks as two patterns, a space and the other blanks (together `\s`): with
  // one pattern the generated lexer compares every blank against a table of
  // all the characters that can start a token before it skips it; with the
  // space on its own, the space (the most frequent character of a task file)
  // is tested first.
  extras: $ => [/ /, /[\t\n\r\f\v]+/, $.comment],

  externals: $ => [
    // Zero-width token before the name of a relation (layout rule, LANGUAGE.md §2.2).
    $._relation_start,
    // Zero-width token before the name of an entry of a relation's TERMINATION list.
    $._termination_item_start,
    // Never produced: tells the scanner that the parser is recovering from an error.
    $._error_sentinel,
    // Never produced: marks places where a `Name :` line cannot continue the
    // construct (before END_INTERPOLATED, after a comparison or arithmetic
    // operator, after AND/OR). There the scanner reports such a line as the start
    // of the next relation, so that tree-sitter inserts a MISSING token or
    // recovers there instead of swallowing the next relation.
    $._recovery_point,
  ],

  word: $ => $.identifier,

  supertypes: $ => [
    $._section,
    $._overall_condition,
  ],

  // Constraints and expressions are choices that would otherwise wrap every
  // constraint and every operand in a hidden node of their own: inlined, the
  // parser builds (and the lowering walks) about a third fewer nodes.
  inline: $ => [$._expression, $._constraint],

  conflicts: $ => [
    [$.pose_literal, $.vector_literal],
  ],

  rules: {
    source_file: $ => repeat($._section),

    _section: $ => choice(
      $.task_section,
      $.environment_section,
      $.graph_section,
      $.relations_section,
      $.global_constraint_section,
      $.termination_conditions_section,
    ),

    task_section: $ => seq('TASK', ':', field('name', $.identifier)),

    environment_section: $ => seq('ENVIRONMENT', ':', field('name', $.identifier)),

    // ---------------------------------------------------------------- graph

    graph_section: $ => seq(
      'GRAPH', ':',
      repeat(choice($.frame_declaration, $.edge_declaration)),
    ),

    frame_declaration: $ => seq(
      field('kind', $.frame_kind),
      commaSep1(field('name', $.identifier)),
    ),

    frame_kind: _ => choice('EFFECTOR', 'OBJECT', 'FRAME'),

    edge_declaration: $ => seq(
      field('name', $.identifier),
      ':',
      field('source', $.identifier),
      choice('->', '→'),
      field('target', $.identifier),
    ),

    // ------------------------------------------------------------ relations

    relations_section: $ => seq('RELATIONS', ':', repeat($.relation_item)),

    relation_item: $ => seq(
      $._relation_start,
      field('name', $.identifier),
      ':',
      optional(field('body', $._constraint)),
      optional(field('termination', $.termination_clause)),
    ),

    termination_clause: $ => seq(
      'TERMINATION', ':',
      repeat($.termination_item),
    ),

    termination_item: $ => seq(
      $._termination_item_start,
      field('name', $.identifier),
      ':',
      field('body', $._constraint),
    ),

    global_constraint_section: $ => seq(
      'GLOBAL_CONSTRAINT', ':',
      field('body', $._constraint),
    ),

    termination_conditions_section: $ => seq(
      'TERMINATION_CONDITIONS', ':',
      repeat($.overall_condition_item),
    ),

    overall_condition_item: $ => seq(
      field('name', $.identifier),
      ':',
      field('body', $._overall_condition),
    ),

    // ---------------------------------------------------------- constraints

    _constraint: $ => choice(
      $.binary_constraint,
      $.not_constraint,
      $.parenthesized_constraint,
      $.fixed_constraint,
      $.start_constraint,
      $.goal_constraint,
      $.interpolation_constraint,
      $.comparison_constraint,
      $.range_constraint,
      $.track_constraint,
    ),

    binary_constraint: $ => choice(
      prec.left(PREC.or, seq(
        field('left', $._constraint),
        field('operator', 'OR'),
        optional($._recovery_point),
        field('right', $._constraint),
      )),
      prec.left(PREC.and, seq(
        field('left', $._constraint),
        field('operator', 'AND'),
        optional($._recovery_point),
        field('right', $._constraint),
      )),
    ),

    not_constraint: $ => prec(PREC.not, seq('NOT', field('body', $._constraint))),

    parenthesized_constraint: $ => seq('(', field('body', $._constraint), ')'),

    // `(x, y, z, rx, ry, rz)` alone, or `FIXED : (…)`.
    fixed_constraint: $ => choice(
      seq('FIXED', optional(':'), field('value', $.pose_literal)),
      field('value', $.pose_literal),
    ),

    start_constraint: $ => seq('START', ':', field('value', $.pose_literal)),

    goal_constraint: $ => seq(
      field('keyword', choice('GOAL', 'ZIEL')),
      ':',
      field('value', $.pose_literal),
    ),

    interpolation_constraint: $ => seq(
      field('kind', $.interpolation_kind),
      optional(':'),
      field('pose', $.pose_literal),
      repeat(seq(optional(','), field('pose', $.pose_literal))),
      optional($._recovery_point),
      field('end', $.interpolation_end),
    ),

    interpolation_kind: _ => choice(...INTERPOLATION_KINDS),

    interpolation_end: _ => choice(...INTERPOLATION_ENDS),

    // A pose 6-tuple (TX, TY, TZ, RX, RY, RZ); the count is checked after parsing.
    pose_literal: $ => seq(
      '(',
      field('element', $._expression),
      ',',
      field('element', $._expression),
      commaTail(field('element', $._expression), 2),
      ')',
    ),

    comparison_constraint: $ => prec.left(PREC.compare, seq(
      field('left', $._expression),
      field('operator', $.comparison_operator),
      optional($._recovery_point),
      field('right', $._expression),
      optional(field('unit', $.unit)),
    )),

    comparison_operator: _ => choice(...COMPARISON_OPERATORS),

    range_constraint: $ => seq(
      field('value', $._expression),
      choice('IN', '∈'),
      '[',
      field('lower', $._expression),
      ',',
      field('upper', $._expression),
      ']',
      optional(field('unit', $.unit)),
    ),

    track_constraint: $ => seq('TRACK', '(', field('dof', $.identifier), ')'),

    // ---------------------------------------------------------- expressions

    _expression: $ => choice(
      $.number_literal,
      $.pi_literal,
      $.identifier,
      $.vector_literal,
      $.parenthesized_expression,
      $.unary_expression,
      $.binary_expression,
      $.call_expression,
      $.member_expression,
    ),

    // A unit directly after a literal (`20 cm`); a unit after the whole right
    // side of a comparison belongs to the comparison.
    number_literal: $ => prec.right(seq(
      field('value', $.number),
      optional(field('unit', $.unit)),
    )),

    number: _ => token(/(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?/),

    pi_literal: _ => choice('PI', 'π'),

    vector_literal: $ => seq(
      '(',
      field('element', $._expression),
      ',',
      field('element', $._expression),
      commaTail(field('element', $._expression), 2),
      ')',
      optional(field('transpose', $.transpose)),
    ),

    transpose: _ => choice('^T', 'ᵀ'),

    parenthesized_expression: $ => seq('(', field('body', $._expression), ')'),

    unary_expression: $ => prec(PREC.unary, seq(
      field('operator', choice('-', '+')),
      field('operand', $._expression),
    )),

    binary_expression: $ => choice(
      ...[
        [PREC.additive, choice('+', '-')],
        [PREC.multiplicative, choice('*', '/', '·', '×')],
      ].map(([p, op]) => prec.left(/** @type {number} */(p), seq(
        field('left', $._expression),
        field('operator', /** @type {Rule} */(op)),
        optional($._recovery_point),
        field('right', $._expression),
      ))),
    ),

    // `SQRT(x)`, `DIST(a, b)`, `TX(t)`, `FORCE(TZ)`, `Rel.TZ(1)`, `CROSS(a, b)`.
    call_expression: $ => prec(PREC.call, seq(
      field('function', choice($.identifier, $.member_expression)),
      field('arguments', $.argument_list),
    )),

    argument_list: $ => seq('(', commaSep(field('argument', $._expression)), ')'),

    // `Kamera.Z_AXIS`, `Transport.ORIGIN`, `Rel.TZ`.
    member_expression: $ => prec(PREC.member, seq(
      field('object', $.identifier),
      '.',
      field('member', $.identifier),
    )),

    // ------------------------------------------------- overall termination

    _overall_condition: $ => choice(
      $.end_condition,
      $.condition_reference,
      $.not_condition,
      $.binary_condition,
      $.parenthesized_condition,
    ),

    // `T = 1`: the end of formal time; its result name is `OK`.
    end_condition: $ => seq('T', '=', field('value', $.number)),

    condition_reference: $ => $.identifier,

    not_condition: $ => prec(PREC.not, seq('NOT', field('body', $._overall_condition))),

    binary_condition: $ => choice(
      prec.left(PREC.or, seq(
        field('left', $._overall_condition),
        field('operator', 'OR'),
        field('right', $._overall_condition),
      )),
      prec.left(PREC.and, seq(
        field('left', $._overall_condition),
        field('operator', 'AND'),
        field('right', $._overall_condition),
      )),
    ),

    parenthesized_condition: $ => seq('(', field('body', $._overall_condition), ')'),

    // ------------------------------------------------------------- lexical

    unit: _ => token(choice(
      /(mm|cm|m|grad|deg|°|rad)\/s(\^2|²)/,
      /(mm|cm|m|grad|deg|°|rad)\/s/,
      'mm', 'cm', 'm', 'grad', 'deg', '°', 'rad', 's', 'N', 'Nm',
    )),

    // Unicode identifiers (XID_Start XID_Continue* without U+00B7 `·`, which is
    // the product operator); a hyphen is not part of a name. The ASCII
    // alternative matches nothing the Unicode one does not; it gives ASCII
    // names their own lexer states, where a character is tested with a few
    // comparisons instead of a binary search through ~800 Unicode ranges.
    identifier: _ => token(choice(
      /[A-Za-z_][A-Za-z0-9_]*/,
      /[_\p{L}\p{Nl}][_\p{L}\p{Nl}\p{Mn}\p{Mc}\p{Nd}\p{Pc}]*/,
    )),

    comment: _ => token(seq('#', /.*/)),
  },
});
