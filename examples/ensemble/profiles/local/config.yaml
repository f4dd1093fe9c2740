# snakemake --profile profiles/local: this machine, two cores.
cores: 2
keep-going: true
printshellcmds: true
