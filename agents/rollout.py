"""`python -m agents.rollout`: the baseline rollout's command (agents.evaluation.rollout)."""

from agents.evaluation.rollout import main

if __name__ == "__main__":
    main()
