"""`python -m agents.video`: the episode video's command (agents.evaluation.video)."""

from agents.evaluation.video import main

if __name__ == "__main__":
    main()
