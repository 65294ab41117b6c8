#!/bin/sh
# A Prescribed displacement expression that muParser rejects: status 2, but
# 6 lines on stderr (deal.II's FunctionParser prints the parser's message to
# std::cerr before pdfe's one line). Run from the repository root.
build/pdfe tests/cli/scenes/small.prm \
  --set 'Loads/Prescribed displacement=y=min: 0, 0; y=max: 0, 2\e-5*t' --output /tmp/pdfe_expression
echo "exit status $?"
