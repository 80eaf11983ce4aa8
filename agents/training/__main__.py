"""`python -m agents.training curves RUN [RUN ...] --out PNG`: learning curves of a recipe's
seeds (agents.training.curves)."""

from agents.training.curves import main

if __name__ == "__main__":
    main()
