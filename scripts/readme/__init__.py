"""The generated parts of README.md and docs/results.md (scripts/update_readme.py is the command):
claims (the paper's claims and their verdicts), tables (one study's section), thrusters (the
thruster level), tuning (the tunings, the chattering of the reference law), figures, and
splicing (all of it between the markers). Standard library only, with scripts/uvms_tools.py."""
