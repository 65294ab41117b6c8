#!/bin/sh
# check_csv.sh PROGRAM FILE
# Runs the awk PROGRAM on the data rows of the CSV FILE (rows from NR == 2),
# with col["name"] the column of each name of the header; the check's exit
# status is PROGRAM's (awk's exit), 1 when FILE is missing or empty.
program=$1 file=$2
[ -s "$file" ] || { echo "missing or empty: $file"; exit 1; }
exec awk -F, "NR == 1 { for (c = 1; c <= NF; ++c) col[\$c] = c; next } $program" "$file"
