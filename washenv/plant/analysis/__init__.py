"""Analysis of the plant, for its validation only (the tests and docs/plant.md): the
four-foot quasi-static slip and lift-off model, the mechanical energy of the bodies and
the tub displaced as a free vibration's start.
Nothing in an env step imports them."""
