from sccli.cli import main

if __name__ == "__main__":  # a spawned worker process re-imports this module: do nothing then
    main()
