# Picked up automatically (through the top-level `profiles` link) by `snakemake`.
cores: 2
scheduler: greedy
rerun-incomplete: true
show-failed-logs: true
printshellcmds: false
