"""The README stays true: its two commands, every parameter key, CI calling the test command."""

from pathlib import Path

from purvis_ros.model.parameters import SPECS

REPO = Path(__file__).resolve().parent.parent
README = (REPO / 'README.md').read_text()


def test_readme_documents_every_model_parameter():
    missing = [s.key for s in SPECS if f'`{s.key}`' not in README]
    assert missing == []


def test_readme_gives_the_two_commands_and_ci_runs_the_test_one():
    assert 'make demo' in README and 'make test' in README
    ci = (REPO / '.ci' / 'run').read_text()
    assert 'make test' in ci


def test_every_shipped_config_is_listed_in_the_readme():
    for path in sorted((REPO / 'config').glob('*.yaml')):
        assert f'`{path.name}`' in README, path.name
