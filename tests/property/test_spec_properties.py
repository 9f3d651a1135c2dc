"""The loader on generated documents: every YAML text ends in a Spec or in problems that
each have a line, and a spec's own YAML loads back as the spec it was made from."""

from hypothesis import given

from lsyspipe.errors import SpecError
from lsyspipe.spec import loads

from ..strategies import documents, spec_yaml, specs


@given(documents())
def test_loading_any_document_gives_a_spec_or_located_problems(text):
    try:
        loads(text, file="doc.yaml")
    except SpecError as error:
        assert error.problems
        assert all(p.line >= 1 and p.column >= 1 and p.message for p in error.problems)


@given(specs(stochastic=True))
def test_a_spec_written_as_yaml_loads_as_the_spec_it_was_made_from(spec):
    loaded = loads(spec_yaml(spec), file="generated.yaml")
    assert (loaded.axiom, loaded.seed) == (spec.axiom, spec.seed)
    assert (loaded.angle.text, loaded.scale.text, loaded.heading.value) == (
        spec.angle.text,
        spec.scale.text,
        spec.heading.value,
    )
    assert {s: (r.successors, r.weights) for s, r in loaded.rules.items()} == {
        s: (r.successors, r.weights) for s, r in spec.rules.items()
    }
