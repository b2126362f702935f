"""origami-sym: symbolic-numeric derivation engine for parallelogram origami.

The specification is Xu, Tobasco & Plucinsky, "an effective plate theory for
parallelogram origami derived from bar-and-hinge elasticity"; equations are
cited by their LaTeX ``\\label`` (for example ``eq:MechConstruct1``).

Layers (imports point down only)::

    designs -> kinematics -> (tensors -> identities -> codegen) -> cli
"""

__version__ = "0.1.0"
