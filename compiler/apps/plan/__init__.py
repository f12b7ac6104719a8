"""``skillc plan``: the Fast Learner front end (Decider, Critic, Learner) over a skill library."""
