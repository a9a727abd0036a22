"""Chapter 2: configuration space. Grübler's formula (book eq. 2.4)."""

from __future__ import annotations

from mrkit.cspace import grubler

from ._registry import Answer, omit, part


@part(
    "2.1",
    "Grübler: the PUU parallel surgical manipulator",
    book={"dof": 3},
    rtol=0,
    atol=0,
)
def ex_2_1() -> Answer:
    # N = 8 links: ground, the moving platform and two links per leg (three legs).
    # J = 9 joints: per leg one prismatic (1 dof) and two universal joints (2 dof each).
    legs = 3
    freedoms = [1, 2, 2] * legs
    return {"dof": grubler(links=2 + 2 * legs, joint_freedoms=freedoms, m=6)}


@part("2.2a", "Three rigid bodies moving freely in space", book={"dof": 18}, rtol=0, atol=0)
def ex_2_2a() -> Answer:
    # Each spatial rigid body has 6 dof; with no joints Grübler gives m (N - 1) with N - 1 = 3
    # bodies besides ground.
    return {"dof": grubler(links=4, joint_freedoms=[], m=6)}


@part(
    "2.2b",
    "Three bodies, each touching at least one other",
    book={"dof": 16},
    rtol=0,
    atol=0,
)
def ex_2_2b() -> Answer:
    # Each body touches at least one other: at least two independent contacts join the three
    # bodies in a chain (A-B, B-C). Each contact is one equality constraint (distance = 0), so it
    # removes one freedom: dof = 6 * 3 - 2 independent constraints.
    free = grubler(links=4, joint_freedoms=[], m=6)
    independent_contacts = 2
    return {"dof": free - independent_contacts}


omit("2.3", "the scissor jack's links and joints are given only by a photograph (Figure 2.2)")
omit("2.4", "the lamp's links and joints are given only by a drawing (Figure 2.3)")
omit("2.5", "a description of C-space topology, not a computation")
omit("2.6", "a question of topology, not a computation")
omit("2.7", "a question of representation, not a computation")
omit("2.8", "an implicit and an explicit representation of a circle, written by hand")
omit("2.9", "symbolic constraint derivation from a figure (2.5)")
omit("2.10", "a workspace sketch and a discussion")
