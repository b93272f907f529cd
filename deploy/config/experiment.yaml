# vil experiment: the paper's experiment (issue 7). Every key is required;
# each has a flag of the same name (--runs, --first-seed, --strategies, ...)
# that overrides it. Paths are absolute, relative to the working directory,
# or else relative to deploy/.
experiment:
  runs: 4                   # traffic seeds per strategy (the paper: 4)
  first_seed: 1             # the seeds are first_seed .. first_seed + runs - 1, the same for every strategy
  demand_scale: [1.0]       # SUMO's scale of the scenario's demand; every strategy runs the same seeds at each scale
  strategies: [baseline, proposed]  # any strategy of config/planner.yaml; the first is the reference
  jobs: 2                   # runs at a time (one per core)
  cpu_per_run: true         # each of those runs on CPUs of its own (the allowed CPUs split into `jobs` groups)
  duration_s: 1500          # simulated seconds at most per run; a run ends when the ego reaches its route end
  first_domain: 150         # runs take free DDS domains of first_domain .. first_domain + 79
  scenario: ""              # "" = the twin's configured scenario (config/twin.yaml)
  planner_config: ""        # "" = config/planner.yaml: the strategy weights of every run
  executor: local           # local: the runs as child processes here | slurm: one Slurm job array (docs/cluster.md)
  slurm:                    # --executor slurm only; the experiment folder must be on a file system every node shares
    partition: ""           # "" = the cluster's default partition
    time_limit: ""          # each task's sbatch --time, e.g. "00:30:00"; "" = the partition's
    cpus_per_task: 2        # one run's twin, planner and actuator unit (docs/cluster.md: what a task needs)
    sbatch_options: []      # passed to sbatch as they are, e.g. ["--mem=2G", "--account=vil"]
