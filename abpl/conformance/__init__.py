"""The ABPL conformance suite as a product: the case format (`case`), the command-line
contract for other implementations (`answers`, `implementations`), the runner (`runner`),
its reports (`reports`) and the feature coverage table (`coverage`). docs/conformance.md
describes all of it."""
