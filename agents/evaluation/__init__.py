"""Evaluation: running policies on episodes and reporting them. The one episode runner,
summaries and paired comparisons and the suite's episodes (episodes), how an episode ended
(ends), the held-out suite (suite), the headroom measurement (headroom), the baseline rollout
(rollout) and the episode videos (video). Uses agents.policies only."""
