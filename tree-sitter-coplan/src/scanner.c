/*
 * External scanner for the coplan task language: the layout rule of
 * LANGUAGE.md §2.2.
 *
 * Appendix A of the seed is ambiguous where a relation's TERMINATION list is
 * followed by the next relation: both look like `Name :`. The entries of a
 * TERMINATION list are indented further than the name of their relation; a
 * `Name :` that starts at or left of that column begins the next relation.
 *
 * The scanner emits two zero-width tokens:
 *   RELATION_START          before the name of a relation,
 *   TERMINATION_ITEM_START  before the name of a TERMINATION entry,
 * and remembers the column of the current relation's name (the only state).
 *
 * A word is only considered when it is followed by `:` and is not a keyword,
 * so constraint text that continues at a small indentation (the seed's own
 * examples are printed flush left) still parses as a constraint.
 */

#include "tree_sitter/parser.h"

#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum TokenType {
  RELATION_START,
  TERMINATION_ITEM_START,
  ERROR_SENTINEL,
  RECOVERY_POINT,
};

#define NO_COLUMN UINT32_MAX
#define MAX_WORD 64

typedef struct {
  uint32_t relation_column;
  /* FNV-1a hash of the name after the last emitted token. Only used to make
   * the serialized state differ between two consecutive relations, which lets
   * tree-sitter accept a zero-width token during error recovery (it ignores
   * zero-width external tokens in error mode unless the state changed; the same
   * token re-scanned at the same place leaves the state unchanged, so this
   * cannot loop). */
  uint32_t name_hash;
} Scanner;

void *tree_sitter_coplan_external_scanner_create(void) {
  Scanner *scanner = calloc(1, sizeof(Scanner));
  if (scanner) {
    scanner->relation_column = NO_COLUMN;
  }
  return scanner;
}

void tree_sitter_coplan_external_scanner_destroy(void *payload) { free(payload); }

unsigned tree_sitter_coplan_external_scanner_serialize(void *payload, char *buffer) {
  Scanner *scanner = (Scanner *)payload;
  memcpy(buffer, &scanner->relation_column, sizeof(uint32_t));
  memcpy(buffer + sizeof(uint32_t), &scanner->name_hash, sizeof(uint32_t));
  return 2 * sizeof(uint32_t);
}

void tree_sitter_coplan_external_scanner_deserialize(void *payload, const char *buffer,
                                                     unsigned length) {
  Scanner *scanner = (Scanner *)payload;
  scanner->relation_column = NO_COLUMN;
  scanner->name_hash = 0;
  if (length >= sizeof(uint32_t)) {
    memcpy(&scanner->relation_column, buffer, sizeof(uint32_t));
  }
  if (length >= 2 * sizeof(uint32_t)) {
    memcpy(&scanner->name_hash, buffer + sizeof(uint32_t), sizeof(uint32_t));
  }
}

/* Characters above ASCII that are operators or unit signs, never part of a name. */
static bool is_operator_char(int32_t c) {
  switch (c) {
    case 0x00B0: /* ° */
    case 0x00B2: /* ² */
    case 0x00B7: /* · */
    case 0x00D7: /* × */
    case 0x2192: /* → */
    case 0x2208: /* ∈ */
    case 0x2260: /* ≠ */
    case 0x2264: /* ≤ */
    case 0x2265: /* ≥ */
    case 0x1D40: /* ᵀ */
      return true;
    default:
      return false;
  }
}

static bool is_word_start(int32_t c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
         (c >= 0x80 && !is_operator_char(c));
}

static bool is_word_char(int32_t c) { return is_word_start(c) || (c >= '0' && c <= '9'); }

static bool is_space(int32_t c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

/* Keywords that may follow a relation or a TERMINATION entry; never a name. */
static const char *const KEYWORDS[] = {
    "TASK",  "ENVIRONMENT", "GRAPH", "RELATIONS", "GLOBAL_CONSTRAINT", "TERMINATION_CONDITIONS",
    "TERMINATION", "AND", "OR", "NOT", "START", "GOAL", "ZIEL", "FIXED", "TRACK", "IN",
    "LINEAR_INTERPOLATED", "QUADRATIC_INTERPOLATED", "CUBIC_INTERPOLATED", "SPLINE_INTERPOLATED",
    "END_INTERPOLATED", "END_LINEAR_INTERPOLATED", "END_QUADRATIC_INTERPOLATED",
    "END_CUBIC_INTERPOLATED", "END_SPLINE_INTERPOLATED", "EFFECTOR", "OBJECT", "FRAME", "PI",
};

static bool is_keyword(const char *word) {
  /* Every keyword is upper-case ASCII and underscores: most names fail this
   * test at their first lower-case letter or digit, without a comparison. */
  for (const char *c = word; *c; c++) {
    if (!((*c >= 'A' && *c <= 'Z') || *c == '_')) {
      return false;
    }
  }
  for (size_t i = 0; i < sizeof(KEYWORDS) / sizeof(KEYWORDS[0]); i++) {
    if (strcmp(word, KEYWORDS[i]) == 0) {
      return true;
    }
  }
  return false;
}

bool tree_sitter_coplan_external_scanner_scan(void *payload, TSLexer *lexer,
                                              const bool *valid_symbols) {
  Scanner *scanner = (Scanner *)payload;

  /*
   * During error recovery every symbol is valid. A `Name :` that is the first
   * token of its line still starts a relation (or, indented deeper than the
   * current relation, a TERMINATION entry), so that one typo does not turn the
   * rest of the RELATIONS section into an ERROR node. Anywhere else the
   * internal lexer does the work.
   */
  bool recovering = valid_symbols[ERROR_SENTINEL];
  /*
   * Where RECOVERY_POINT is valid (after a pose inside an interpolation block,
   * after a comparison or arithmetic operator, after AND/OR), a `Name :` line
   * cannot continue the construct: something is missing. Reporting it as
   * RELATION_START, which is not valid in that state, makes tree-sitter insert
   * a MISSING token (`END_INTERPOLATED`, an operand) or recover at that line
   * instead of swallowing the next relation.
   */
  bool unclosed = !recovering && valid_symbols[RECOVERY_POINT];
  bool relation_ok = recovering || unclosed || valid_symbols[RELATION_START];
  bool item_ok = recovering || valid_symbols[TERMINATION_ITEM_START];
  if (!relation_ok && !item_ok) {
    return false;
  }

  bool line_start = false;
  while (is_space(lexer->lookahead)) {
    if (lexer->lookahead == '\n' || lexer->lookahead == '\r') {
      line_start = true;
    }
    lexer->advance(lexer, true);
  }
  /* Both tokens are zero-width: they end before the name. */
  lexer->mark_end(lexer);

  if (!is_word_start(lexer->lookahead)) {
    return false; /* a comment, an operator, a number or the end of the file */
  }
  uint32_t advanced = 0; /* characters of the word and the blanks after it */

  char word[MAX_WORD + 1];
  size_t length = 0;
  bool ascii = true;
  uint32_t hash = 2166136261u;
  while (is_word_char(lexer->lookahead)) {
    hash = (hash ^ (uint32_t)lexer->lookahead) * 16777619u;
    if (lexer->lookahead >= 0x80) {
      ascii = false;
    }
    if (length < MAX_WORD) {
      word[length++] = (char)lexer->lookahead;
    }
    lexer->advance(lexer, false);
    advanced++;
  }
  word[length] = '\0';

  while (lexer->lookahead == ' ' || lexer->lookahead == '\t') {
    lexer->advance(lexer, false);
    advanced++;
  }
  if (lexer->lookahead != ':') {
    return false; /* an expression that continues a constraint */
  }
  if (ascii && is_keyword(word)) {
    return false; /* `START :`, `TERMINATION :`, a section header */
  }
  /* get_column re-reads the line from its start: ask only for a `Name :`
   * that is not a keyword, the only place where the column matters. */
  uint32_t here = lexer->get_column(lexer);
  uint32_t column = here >= advanced ? here - advanced : 0;
  if ((recovering || unclosed) && !line_start && column != 0) {
    return false; /* not the first token of its line */
  }

  bool deeper = scanner->relation_column == NO_COLUMN || column > scanner->relation_column;
  if (recovering || unclosed) {
    /* No relation seen yet: a `Name :` at a line start can only begin one. */
    deeper = scanner->relation_column != NO_COLUMN && column > scanner->relation_column;
  }
  if (item_ok && (deeper || !relation_ok)) {
    scanner->name_hash = hash;
    lexer->result_symbol = TERMINATION_ITEM_START;
    return true;
  }
  if (relation_ok) {
    scanner->relation_column = column;
    scanner->name_hash = hash;
    lexer->result_symbol = RELATION_START;
    return true;
  }
  return false;
}
