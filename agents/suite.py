"""`python -m agents.suite`: the held-out suite's command (agents.evaluation.suite)."""

from agents.evaluation.suite import main

if __name__ == "__main__":
    main()
