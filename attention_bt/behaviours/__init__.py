"""The py_trees leaves of the attention tree: the base class, Topics2BB inputs, checks
(answer at once), actions (take time) and the mode-specific leaves.

Every behaviour declares the blackboard keys it reads and writes as class attributes
(:class:`~attention_bt.behaviours.base.AttentionBehaviour`); the schema in
:mod:`attention_bt.blackboard` lists them and a test keeps the two in step.
"""
