# snakemake --profile profiles/slurm: every rule a Slurm job (Snakemake 7.19
# and later, --slurm), with the threads and memory each rule declares. Set the
# account and partition of your cluster; not run on the development machine.
slurm: true
jobs: 100
default-resources:
  - slurm_account=YOUR_ACCOUNT
  - slurm_partition=YOUR_PARTITION
  - runtime=60
latency-wait: 60
keep-going: true
printshellcmds: true
