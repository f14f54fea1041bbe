# Snakemake 7 profile for Slurm in cluster mode (used by `ebcs-sweep --profile slurm`).
# Snakemake's own --slurm executor needs Slurm accounting (sacct) and an account; many
# clusters have neither, so jobs go through plain sbatch and their state is read back with
# squeue/scontrol (sacct where present) by slurm-status.py. Each job asks for what its
# rule declares: threads, mem_mb and runtime (minutes). A cell's stages form one group
# ("ebcs"), so a run of sample -> triangulate -> filtrations -> persistences -> summaries is
# one Slurm job; ebcs-sweep adds --group-components ebcs=<cells_per_job> to batch several.
# Add site options (partition, account, QoS) to `cluster:` below or with
#   ebcs-sweep ... -- --cluster "sbatch ... --partition=NAME"
cluster: "sbatch --parsable --job-name=ebcs --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime} --output=logs/slurm/%j.out --error=logs/slurm/%j.out"
cluster-status: "slurm-status.py"
cluster-cancel: "scancel"
jobs: 100
latency-wait: 30
max-status-checks-per-second: 2
local-cores: 1
