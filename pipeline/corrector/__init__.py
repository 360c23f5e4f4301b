"""The skill-transition corrector: its inputs (:mod:`.obs`), network (:mod:`.net`), search
teacher (:mod:`.search`), RL env (:mod:`.env`), behaviour cloning (:mod:`.bc`) and PPO
fine-tuning (:mod:`.rl`)."""

from pipeline.corrector.net import TransitionFeatures

# the released correctors' zips pickle the features extractor as ``pipeline.corrector.TransitionFeatures``
__all__ = ["TransitionFeatures"]
