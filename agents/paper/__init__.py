"""The paper's reproduction (Schiavi, Flacco, Bicchi, ICRA 2009) in simulation: every table
and figure in one command (reproduce; `python -m agents.paper`), Table I's VST and avoidance
experiments (evaluate) and the 2-D C-space study (cspace2d). Uses agents.policies and
agents.evaluation."""
