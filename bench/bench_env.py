"""Env throughput benchmark; same as `jump bench env`. Usage: python bench/bench_env.py [--out F]."""

from pipeline.cli import app

if __name__ == "__main__":
    app(["bench", "env", *__import__("sys").argv[1:]])
