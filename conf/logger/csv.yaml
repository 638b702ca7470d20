# Per-iteration CSV in the run directory (always written) and a progress line on the terminal.
name: csv
print_every: 1
