# The two commands of the README:
#   make run    set everything up and run the flagship scenario
#   make test   set everything up and run all tests
.PHONY: setup run test bench fmt lint

setup:
	scripts/setup.sh

run:
	scripts/run.sh

test:
	scripts/test.sh

bench:
	cargo bench -p mimic-cosim --bench master_overhead

fmt:
	cargo fmt --all

lint:
	cargo clippy --release --workspace --all-targets
