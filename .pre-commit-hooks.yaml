# pre-commit hooks (https://pre-commit.com) for repositories that keep coplan
# tasks. Both run the `coplanc` on PATH, installed once from a clone of this
# repository with `cargo install --path crates/coplanc --locked`:
# pre-commit's `language: rust` runs `cargo install --path .` at the
# repository root, which is a virtual workspace manifest.
#
# Extra arguments go before the `--` that ends the options, for example
# `args: [--cell-path, robots, --]`.

- id: coplanc-check
  name: coplanc check
  description: >-
    Checks the staged coplan tasks (syntax, names, graph, types and units,
    consistency, plannability) and refuses the commit on errors. Needs
    `coplanc` on PATH (cargo install --path crates/coplanc --locked).
  entry: coplanc check
  args: [--]
  language: system
  files: \.coplan$

- id: coplanc-fmt
  name: coplanc fmt
  description: >-
    Rewrites the staged coplan tasks in the canonical layout; a file it
    changes fails the commit until it is staged again. Needs `coplanc` on
    PATH (cargo install --path crates/coplanc --locked).
  entry: coplanc fmt
  args: [--]
  language: system
  files: \.coplan$
