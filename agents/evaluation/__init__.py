"""Evaluation: running policies on episodes and reporting them. The one episode runner,
summaries and paired comparisons and the suite's episodes (episodes), how an episode ended
(ends), the held-out suite (suite), the headroom measurement (headroom), the baseline rollout
(rollout), the episode videos (video) and demonstrations as Minari datasets (datasets). Uses agents.policies only."""
