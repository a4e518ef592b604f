"""Query and description phrasings of the benchmark generator.

FROZEN: the reported numbers (docs/evaluation.md, "Published baseline") were measured with these phrasings and the
seeds of bench/benchmark_seeds.txt; they were committed in their own commit before any tuning and are not edited
afterwards (add new lists under new names instead).  Written for the generator, not taken from the retriever.

``{o}`` = the object, ``{r}`` = the room type, ``{f}`` = the floor (level as written in the map).
"""

STATIC = [
    "{o}",
    "find the {o}",
    "where is the {o}?",
    "I am looking for a {o}",
    "take me to the {o}",
    "can you find a {o} for me",
    "where can I find a {o}?",
    "go to the {o}",
]

ROOM = [
    "the {o} in the {r}",
    "find the {o} in the {r}",
    "where is the {o} in the {r}?",
    "I need the {o} that is in the {r}",
    "go to the {r} and find the {o}",
]

ROOM_FLOOR = [
    "the {o} in the {r} on floor {f}",
    "find the {o} in the {r} on level {f}",
    "where is the {o} in the {r} on the floor {f}?",
    "go to the {r} on floor {f} and look for the {o}",
]

#: moved, never-mapped and viewpoint-only queries use the static phrasings (the user does not know the difference)
RELOCATED = STATIC
UNMAPPED = STATIC
VIEWPOINT = STATIC

#: room descriptions: first sentence (the type), then the contents
DESCRIPTION_TYPE = [
    "A {r}.",
    "This is a {r}.",
    "A {r} on floor {f}.",
    "The room is used as a {r}.",
]
DESCRIPTION_CONTENTS = [
    "It has {items}.",
    "It contains {items}.",
    "There are {items}.",
    "Inside: {items}.",
]
