"""The nodes' bodies: each a thin adapter from topics and services to the core, run by ros.node.run."""
