# Picked up automatically (through the top-level `profiles` link) by `snakemake`.
cores: 2
scheduler: greedy
rerun-incomplete: true
show-failed-logs: true
printshellcmds: false
# a config given with --configfile replaces config/config.yaml instead of being merged into
# it, so a small config (config/test/) runs exactly the studies it lists
replace-workflow-config: true
