# cloth2tex in a container: a build stage compiles the binary, the runtime
# stage holds it alone (the model and the template specs are built in).
#
#   docker build -t cloth2tex .
#   docker run --rm -v "$PWD/out:/out" cloth2tex fit --example tshirt --out /out/example

FROM rust:1-slim-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked -p cloth2tex-cli && cp target/release/cloth2tex /usr/local/bin/cloth2tex

FROM debian:bookworm-slim
COPY --from=build /usr/local/bin/cloth2tex /usr/local/bin/cloth2tex
WORKDIR /work
ENTRYPOINT ["cloth2tex"]
CMD ["--help"]
