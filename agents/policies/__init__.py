"""Policies: what a policy is and the one way to load one. The baselines (BaselinePolicy,
EscapePolicy and the env overrides they run under, agents.policies.baselines), the one loader
of every policy spec (agents.policies.loading `load_policy`: baseline names, rule specs,
random, a saved SB3 model with its VecNormalize statistics) and the torch threads a process
running one takes (agents.policies.cores). Imports nothing else of agents."""
