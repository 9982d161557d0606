format: something-else
