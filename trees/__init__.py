"""Behaviour-tree factories: one subtree per attention mode, and the root."""

from .disabled import create_disabled
from .location import create_location
from .root import create_attention_tree, create_mode_dispatcher
from .scanning import create_scanning
from .seeking import create_seeking
from .social import create_social
from .tree import AttentionTree

__all__ = [
    "AttentionTree",
    "create_attention_tree",
    "create_disabled",
    "create_location",
    "create_mode_dispatcher",
    "create_scanning",
    "create_seeking",
    "create_social",
]
